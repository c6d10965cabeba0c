"""The real-time programs (issue 29): ``cranedrake controller``, ``cranedrake plant-sim`` and
``cranedrake hil``, each from a scenario file with a ``realtime`` section.

* ``run_controller``: the controller diagram alone (``crane_loop.build_crane_controller``)
  on the scenario's bus, paced to real time. It starts as a controller on a crane does: waiting
  for the first sensor message, checking it (``supervisor``: a sensor out of range stops the
  program with ``RefusedStart``, naming the sensor), then fading onto the law.
  The torque's feed-forward is seated on the torque the drive reports at the first message
  (``supervisor``); the PID's integral starts at 0. The drive holds the boom on its brake
  until the controller drives (the commands' ``hold``).
* ``run_plant_sim``: the simulated crane (``build_crane_plant_sim``) of the scenario's sea and
  crane, started at rest with the cable at its initial angle, paced to real time: the
  hardware's stand-in. Returns its ``RunRecord``.
* ``run_hil``'s CLI twin, ``cranedrake hil``, is in ``cli``.

A program's bus is ``bus(url)``: within one process every program given the same
``memq://`` URL shares one ``DrakeLcm`` (so that the controller and the simulated crane can
run in two threads of one process, as the tests do); ``udpm://`` URLs, given by the user
for their own network, reach other processes and machines.

Each program advances its simulator in slices of ``SLICE`` seconds, so that a refusal or an
interrupt (Ctrl-C) stops it between slices, and its message log is then written whole
(atomically), or not at all.
"""

from __future__ import annotations

import threading
from dataclasses import dataclass

import numpy as np
from pydrake.lcm import DrakeLcm
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator

from cranedrake.builders.crane3d import CABLE_OUT, SLEW
from cranedrake.builders.parts import BOOM_STATE, CABLE, start_mru
from cranedrake.files.record import RunRecord
from cranedrake.params import require
from cranedrake.realtime.crane_loop import (
    build_crane_controller,
    build_crane_plant_sim,
    check_lcm_url,
)
from cranedrake.realtime.message_log import MessageLog
from cranedrake.realtime.messages import CRANE3D, PLANAR
from cranedrake.realtime.supervisor import MODES
from cranedrake.systems.boom_cargo_plant import holding_torque

#: The programs' slice of simulated time between checks [s].
SLICE = 0.1
_BUSES: dict = {}
_BUSES_LOCK = threading.Lock()


class RefusedStart(ValueError):
    """The controller refused to start: a sensor read out of its range (the message names it)."""


def bus(url: str) -> DrakeLcm:
    """The ``DrakeLcm`` of ``url`` (module docstring): one per ``memq://`` URL in a process."""
    check_lcm_url(url)
    if not url.startswith("memq://"):
        return DrakeLcm(url)
    with _BUSES_LOCK:
        if url not in _BUSES:
            _BUSES[url] = DrakeLcm(url)
        return _BUSES[url]


def message_set(scenario):
    """The scenario's crane's message set (``realtime.messages``): the 3-D crane's with a
    ``crane3d`` section, else the planar crane's."""
    return CRANE3D if scenario.crane3d is not None else PLANAR


def _settings(scenario):
    rt = scenario.realtime
    require(rt is not None, "scenario realtime", "a realtime section (see the scenario keys)",
            scenario.name, "realtime")  # fmt: skip
    return rt


def _advance(sim, duration, progress, check=None):
    t = 0.0
    while t < duration - 1e-12:
        t = min(duration, t + SLICE)
        sim.AdvanceTo(t)
        if progress is not None:
            progress(t, duration)
        if check is not None:
            check()


@dataclass
class ControllerRun:
    """What the controller did: its supervisor's status every command period (``t``,
    ``status``: ``Supervisor``'s five rows) and the achieved real-time rate."""

    t: np.ndarray
    status: np.ndarray
    rate_achieved: float

    def modes(self) -> list:
        return [MODES[int(m)] for m in self.status[0]]


def run_controller(scenario, duration: float, realtime_rate: float = 1.0, log_path=None,
                   progress=None) -> ControllerRun:  # fmt: skip
    """The controller of ``scenario`` for ``duration`` seconds (module docstring); every
    message on the bus written to ``log_path`` (.npz) at the end, when given."""
    import time

    rt = _settings(scenario)
    require(np.isfinite(duration) and 0 < duration <= 86400, "duration", "in (0, 86400] s",
            duration)  # fmt: skip
    lcm = bus(rt.lcm_url)
    log = None
    if log_path is not None:
        log = MessageLog(message_set(scenario))
        log.attach(lcm)
    if scenario.crane3d is not None:
        from cranedrake.realtime.crane3d_loop import build_crane3d_controller

        ctrl = build_crane3d_controller(scenario.crane3d, scenario.swing, lcm,
                                        rt.command_period, rt.safety)  # fmt: skip
        guards, status_port = list(ctrl.supervisors.values()), "luff"
        config = ctrl.config()
    else:
        ctrl = build_crane_controller(scenario.crane, scenario.feedback, lcm,
                                      command_period=rt.command_period,
                                      safety=rt.safety)  # fmt: skip
        guards, status_port, config = [ctrl.supervisor], None, None
    ctrl.warm_up(ctrl.diagram.CreateDefaultContext())  # its kernel, before the clock
    sim = Simulator(ctrl.diagram)
    if config is not None:
        ApplySimulatorConfig(config, sim)
    context = sim.get_mutable_context()
    sim.set_target_realtime_rate(realtime_rate)
    sim.Initialize()

    def check():
        for guard in guards:
            why = guard.refusal(guard.GetMyContextFromRoot(context))
            if why is not None:
                raise RefusedStart(why)

    wall = time.perf_counter()
    try:
        _advance(sim, duration, progress, check)
    finally:
        if log is not None:
            log.save(log_path)
    log_of = ctrl.status_log if status_port is None else ctrl.status_logs[status_port]
    status = log_of.FindLog(context)
    return ControllerRun(status.sample_times(), status.data(),
                         sim.get_context().get_time() / (time.perf_counter() - wall))  # fmt: skip


#: The simulated cranes' records: the one diagrams' channels (``builders.parts``,
#: ``builders.crane3d``), and each drive's applied torque.
PLANT = {"cable": CABLE, "boom": BOOM_STATE}
PLANT_3D = {"cable": CABLE, "cable_out_of_plane": CABLE_OUT, "slew": SLEW, "boom": BOOM_STATE}


def run_plant_sim(scenario, duration: float, realtime_rate: float = 1.0, silent=(),
                  progress=None) -> RunRecord:  # fmt: skip
    """The simulated crane of ``scenario`` for ``duration`` seconds (module docstring),
    silent within ``silent`` [(start, end), ...], started at rest at its luff (and slew)
    angle with the cable at ``theta0`` (and ``phi0``); its record: the cable, the boom (the
    3-D crane's also phi and sigma) and the torque each drive applied (the commanded one, or
    its brake's)."""
    rt = _settings(scenario)
    require(np.isfinite(duration) and 0 < duration <= 86400, "duration", "in (0, 86400] s",
            duration)  # fmt: skip
    lcm = bus(rt.lcm_url)
    if scenario.crane3d is not None:
        from cranedrake.realtime.crane3d_loop import build_crane3d_plant_sim
        from cranedrake.systems.crane3d_plant import holding_torques_3d

        crane = scenario.crane3d
        slew, luff = crane.slew_angle, crane.crane.boom.luff_angle
        built = build_crane3d_plant_sim(
            crane, scenario.motion, lcm, holding_torques_3d(crane, slew, luff),
            scenario.operator, scenario.mru, scenario.wind, rt.sensor_period, silent,
        )  # fmt: skip
        start = ((slew, luff, scenario.theta0, scenario.phi0),)  # set_state's q
        channels, torques = PLANT_3D, {"slew_torque": "slew_torque", "luff_torque": "luff_torque"}
    else:
        crane = scenario.crane
        hold = holding_torque(crane.boom.luff_angle, scenario.theta0, crane)
        built = build_crane_plant_sim(crane, scenario.motion, lcm, hold,
                                      sensor_period=rt.sensor_period, silent=silent)  # fmt: skip
        start = (crane.boom.luff_angle, scenario.theta0)  # set_state's beta, theta
        channels, torques = PLANT, {"luff_torque": "torque"}
    sim = Simulator(built.diagram)
    context = sim.get_mutable_context()
    built.plant.set_state(built.plant.GetMyMutableContextFromRoot(context), *start)
    start_mru(context, built.mru, scenario.motion)
    built.warm_up(context)  # its kernels, before the clock
    sim.set_target_realtime_rate(realtime_rate)
    sim.Initialize()
    _advance(sim, duration, progress)
    logs = {k: lg.FindLog(context) for k, lg in built.logs.items()}
    t = logs["cable"].sample_times()
    signals, units = {}, {}
    for key, channel in channels.items():
        for name, unit, row in zip(channel.names, channel.units, logs[key].data(), strict=True):
            signals[name], units[name] = row, unit
    for name, key in torques.items():
        signals[name], units[name] = logs[key].data()[0], "N m"
    return RunRecord(t=t, signals=signals, units=units, horizon=float(t[-1]) if t.size else 0.0)


def run_scenario_hil(scenario, duration: float, realtime_rate: float = 1.0, silent=(),
                     log: MessageLog | None = None):  # fmt: skip
    """``crane_loop.run_hil`` on a scenario's crane, sea, law and ``realtime`` settings (the
    controller already running at t = 0, as the one diagram's); a 3-D crane's
    ``crane3d_loop.run_hil3d`` with its operator's hoist, MRU, wind and start angles."""
    rt = _settings(scenario)
    if scenario.crane3d is not None:
        from cranedrake.realtime.crane3d_loop import run_hil3d

        return run_hil3d(scenario.crane3d, scenario.motion, scenario.swing, duration,
                         scenario.operator, scenario.mru, scenario.wind, scenario.theta0,
                         scenario.phi0, realtime_rate, rt.lcm_url, rt.sensor_period,
                         rt.command_period, rt.safety, silent, log)  # fmt: skip
    from cranedrake.realtime.crane_loop import run_hil

    return run_hil(scenario.crane, scenario.motion, scenario.feedback, duration,
                   realtime_rate=realtime_rate, lcm_url=rt.lcm_url,
                   sensor_period=rt.sensor_period, command_period=rt.command_period,
                   safety=rt.safety, silent=silent, log=log)  # fmt: skip


def record_figure(record: RunRecord, title: str):
    """The cable angle, the boom's luff angle and the luff torque of a real-time record (a
    replayed log or the simulated crane's) against time; a 3-D crane's also the
    out-of-plane angle, the slew angle and the slew torque."""
    import matplotlib.pyplot as plt

    mega = lambda v: np.asarray(v) * 1e-6  # noqa: E731
    rows = [("theta", "cable angle [deg]", np.degrees),
            ("phi", "out-of-plane angle [deg]", np.degrees),
            ("beta", "luff angle [deg]", np.degrees), ("sigma", "slew angle [deg]", np.degrees),
            ("luff_torque", "luff torque [MN m]", mega),
            ("slew_torque", "slew torque [MN m]", mega)]  # fmt: skip
    rows = [r for r in rows if r[0] in record]
    fig, axes = plt.subplots(len(rows), 1, figsize=(9, 2.2 * len(rows) + 0.8), sharex=True)
    t = np.asarray(record.t, dtype=float)
    # a silence in the messages is a gap, not a line across it
    gaps = np.nonzero(np.diff(t) > 2.5 * np.median(np.diff(t)))[0] + 1 if t.size > 2 else []
    for ax, (key, label, convert) in zip(np.atleast_1d(axes), rows, strict=True):
        ax.plot(np.insert(t, gaps, np.nan), np.insert(convert(record[key]), gaps, np.nan), lw=0.9)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    np.atleast_1d(axes)[-1].set_xlabel("t [s]")
    fig.suptitle(title)
    fig.tight_layout()
    return fig


def parse_silent(text: str) -> tuple:
    """``--silent 2:3,10:12`` as ((2.0, 3.0), (10.0, 12.0)) [s]; refused by name if not."""
    out = []
    for part in filter(None, (p.strip() for p in (text or "").split(","))):
        a, sep, b = part.partition(":")
        try:
            start, end = float(a), float(b)
        except ValueError:
            start = end = float("nan")
        require(sep == ":" and 0 <= start < end, "--silent", "START:END[,START:END...] in s "
                "with 0 <= START < END", part)  # fmt: skip
        out.append((start, end))
    return tuple(out)
