"""What the scale experiment's lanes start from (``lanes.experiment`` is their kernel): a lane's
definition (``ExperimentLane``) and its checks, the platform's deck motion and the tilt
sensor's noise recorded once from the diagram's own systems (``deck_record``,
``noise_record``), and the kernel's per-lane parameter arrays (``prepare``).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, replace

import numpy as np
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator
from pydrake.systems.framework import DiagramBuilder

from cranedrake.builders.experiment import (
    CLEARANCE,
    EXPERIMENT_CONFIG,
    AddPlatformDeck,
    build_scale_experiment,
)
from cranedrake.builders.experiment_parts import STICK_BAND
from cranedrake.lanes.stepping import (
    next_sample_time,
)
from cranedrake.params import BoomServo, Crane, DelayedFeedback, Sensors
from cranedrake.params._checks import require
from cranedrake.params.observer import CableObserver
from cranedrake.physics.kinematics import (
    boom_line_side,
    feedback_boom_reference,
)
from cranedrake.systems.boom_cargo_plant import (
    holding_torque,
    with_reflected_inertia,
)
from cranedrake.systems.cable_observer import (
    N_ESTIMATE,
    N_MEASUREMENTS,
    N_STATES,
    experiment_observer,
    observer_estimate,
    observer_update,
)
from cranedrake.systems.computed_torque import computed_torque_gains
from cranedrake.systems.sensors import quantize

#: The platform's control period, the lanes' step [s] (``build_scale_experiment``'s default).
# Columns of the kernel's per-lane parameters.
(
    _X0,
    _KL,
    _KP,
    _KI,
    _KD,
    _G,
    _CT_KP,
    _CT_KD,
    _SERVO_TAU,
    _TORQUE_LO,
    _TORQUE_HI,
    _BREAKAWAY,
    _COULOMB,
    _BAND,
    _RESOLUTION,
    _TILT_LAG,
    _TILT_NOISE,
    _CLEARANCE,
    _CONTROL_PERIOD,
    _TILT_PERIOD,
    _BETA0,
    _BETA_DOT0,
    _Z0,
    _HOLD0,
    _TORQUE0,
    _QB0,
    _QC0,
    _THETA0,
) = range(28)
# Integer columns: the delay line's N, the drive (1: computed torque), the observer's use (1)
# and its roll sensor's period in loops m.
_N, _COMPUTED_TORQUE, _OBSERVED, _OBSERVER_M = range(4)


STEP = 1e-3
#: The observer's arrays in ``prepare``'s result, in the kernel's order.
OBSERVER_ARRAYS = ("obs_ad", "obs_c", "obs_c0", "obs_gain", "obs_e", "obs_z0")


#: The logger's period [s]: the statistics are over these samples, as ``outcome``'s.
LOG_PERIOD = 0.005


@dataclass(frozen=True)
class ExperimentLane:
    """One run of the experiment model (module docstring): the arguments of
    ``build_scale_experiment`` that vary between runs."""

    crane: Crane
    sensors: Sensors
    servo: BoomServo
    feedback: DelayedFeedback
    drive: str = "pid"  # or "computed_torque"
    theta0: float = 0.0
    observer: CableObserver | None = None  # the cable-angle observer (None: the raw rebuild)


#: The per-lane statistics, in the kernel's column order.
STATISTICS = (
    "peak_rad",
    "steady_rad",
    "boom_pp_rad",
    "boom_pp_steady_rad",
    "strike_time_s",
    "rms_rad",
)


_DECKS: dict = {}


def deck_record(motion, horizon: float, crane: Crane, periods=()) -> np.ndarray:
    """(steps + 1, 9): the platform deck's [roll, heave, sway] x [value, rate, acceleration]
    at each step, before that step's update (``AddPlatformDeck`` playing ``motion`` from
    home). The platform is stepped through the same instants as in the experiment diagram:
    its own millisecond and the other ``periods`` (the loop's, the tilt sensor's, the
    logger's), whose floating-point multiples fall an ulp off it now and then. Kept in this
    process per (motion, boom, periods); a shorter horizon reuses a longer one."""
    key = (motion, crane.boom, tuple(sorted(set(periods))))
    steps = int(round(horizon / STEP))
    if key in _DECKS and _DECKS[key].shape[0] > steps:
        return _DECKS[key][: steps + 1]
    builder = DiagramBuilder()
    platform, deck = AddPlatformDeck(builder, motion, crane.boom, STEP)
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    platform.set_home(context)
    simulator = Simulator(diagram, context)
    ApplySimulatorConfig(EXPERIMENT_CONFIG, simulator)
    simulator.Initialize()
    sub = deck.GetMyContextFromRoot(simulator.get_context())
    read = (deck.roll_output, deck.heave_output, deck.sway_output)
    out = [np.concatenate([port.Eval(sub) for port in read])]  # before t = 0's update
    t, t_end = 0.0, steps * STEP
    nexts = {period: 0.0 for period in (STEP, *periods)}
    while t < t_end:
        nexts = {
            period: (next_sample_time(t, period) if nt <= t else nt) for period, nt in nexts.items()
        }
        t = min(min(nexts.values()), t_end)
        simulator.AdvanceTo(t)
        if t == nexts[STEP]:
            out.append(np.concatenate([port.Eval(sub) for port in read]))
    _DECKS[key] = np.array(out)
    return _DECKS[key]


_NOISES: dict = {}


def noise_record(lane: ExperimentLane, motion, horizon: float) -> np.ndarray:
    """The tilt sensor's unit noise at each of its readings from 0 to ``horizon``, as the
    lane's experiment diagram, seeded with ``sensors.noise_seed``, reads it (zeros without
    noise). Its ``RandomSource`` starts from the seeded diagram's own state (the diagram
    hands out its generator's draws to its systems in order), and draws in an unrestricted
    update, which Drake applies before the discrete ones: the reading at m T sees the sample
    drawn then. Kept in this process per seed and rate, per motion and whether the sensor lags
    (what comes before the noise source in the diagram)."""
    s = lane.sensors
    period = 1.0 / s.tilt_sample_rate
    readings = int(math.floor(horizon / period + 1e-9)) + 1
    if s.tilt_noise is None:
        return np.zeros(readings)
    key = (s.noise_seed, s.tilt_sample_rate, motion, s.tilt_lag is None)
    if key in _NOISES and _NOISES[key].size >= readings:
        return _NOISES[key][:readings]
    handles = build_scale_experiment(
        lane.crane, motion, lane.feedback, s, lane.servo, drive=lane.drive
    )
    source = handles.diagram.GetSubsystemByName("tilt_noise")
    context = source.CreateDefaultContext()
    context.SetStateAndParametersFrom(source.GetMyContextFromRoot(handles.initial_context()))
    simulator = Simulator(source, context)
    simulator.Initialize()
    out = np.empty(readings)
    for m in range(readings):  # the sample drawn at m T, held until (m + 1) T
        simulator.AdvanceTo((m + 1) * period)
        out[m] = source.get_output_port().Eval(context)[0]
    _NOISES[key] = out
    return out


_PARAMETERS = 28


def _check_lane(lane: ExperimentLane, i: int) -> None:
    s = lane.sensors
    where = f"lane {i}"
    require(isinstance(lane, ExperimentLane), "lanes", "ExperimentLane objects", lane, "lanes")
    require(
        lane.drive in ("pid", "computed_torque"),
        f"{where} drive",
        "pid or computed_torque",
        lane.drive,
        "drive",
    )
    require(
        lane.observer is None or isinstance(lane.observer, CableObserver),
        f"{where} observer",
        "None or a params.CableObserver",
        lane.observer,
        "observer",
    )
    require(
        isinstance(lane.feedback, DelayedFeedback),
        f"{where} feedback",
        "a DelayedFeedback (the lanes run the controlled experiment)",
        lane.feedback,
        "feedback",
    )
    require(
        abs(lane.feedback.sample_period - s.control_period) < 1e-12,
        f"{where} feedback.sample_period",
        f"sensors.control_period ({s.control_period} s)",
        lane.feedback.sample_period,
        "sample_period",
    )
    require(
        s.command_hold,
        f"{where} sensors.command_hold",
        "true (the experiment's computer holds its command)",
        s.command_hold,
        "command_hold",
    )
    require(
        s.encoder_resolution is not None,
        f"{where} sensors.encoder_resolution",
        "a resolution (the experiment's encoders)",
        s.encoder_resolution,
        "encoder_resolution",
    )
    require(
        s.tilt_sample_rate is not None,
        f"{where} sensors.tilt_sample_rate",
        "a rate (the experiment's sampled tilt sensor)",
        s.tilt_sample_rate,
        "tilt_sample_rate",
    )
    require(
        s.breakaway is not None,
        f"{where} sensors.breakaway",
        "a breakaway torque (the stick-slip friction)",
        s.breakaway,
        "breakaway",
    )
    for name, period in (
        ("control_period", s.control_period),
        ("1 / tilt_sample_rate", 1.0 / s.tilt_sample_rate),
    ):
        steps = int(round(period / STEP))
        require(
            steps >= 1 and abs(steps * STEP - period) < 1e-12,
            f"{where} sensors.{name}",
            f"a whole number of the platform's {STEP:g} s steps",
            period,
            name,
        )


def prepare(lanes) -> dict:
    """The kernel's per-lane arrays, and each lane's start as the diagram's
    ``ExperimentDiagram.initial_context`` gives it: the delay line full of theta0, the boom
    on its reference, the PID's integral, the held command and the servo's lag at the torque
    that holds the boom, the encoders on the true angles, the tilt sensor at zero."""
    lanes = list(lanes)
    require(len(lanes) > 0, "lanes", "at least one ExperimentLane", lanes, "lanes")
    n = len(lanes)
    plant, ct = np.zeros((n, 9)), np.zeros((n, 9))
    par, ints = np.zeros((n, _PARAMETERS)), np.zeros((n, 4), dtype=np.int64)
    designs = {}
    for i, lane in enumerate(lanes):
        _check_lane(lane, i)
        crane, s, servo, fb = lane.crane, lane.sensors, lane.servo, lane.feedback
        b = crane.boom
        plant[i] = with_reflected_inertia(crane.numbers, servo.reflected_inertia)
        ct[i] = crane.numbers
        g = servo.torque_per_volt
        row = par[i]
        row[_X0], row[_KL] = b.nominal_tip_x, fb.gain * crane.cargo.cable_length
        volts = servo.in_volts(crane.pid)
        row[_KP], row[_KI], row[_KD] = volts.kp, volts.ki, volts.kd
        row[_G] = g
        row[_CT_KP], row[_CT_KD] = computed_torque_gains(crane)
        row[_SERVO_TAU] = 0.0 if servo.time_constant is None else servo.time_constant
        row[_TORQUE_LO], row[_TORQUE_HI] = servo.torque_range
        row[_BREAKAWAY], row[_COULOMB], row[_BAND] = s.breakaway, s.friction, STICK_BAND
        row[_RESOLUTION] = s.encoder_resolution
        row[_TILT_LAG] = 0.0 if s.tilt_lag is None else s.tilt_lag
        row[_TILT_NOISE] = 0.0 if s.tilt_noise is None else s.tilt_noise
        row[_CLEARANCE] = CLEARANCE
        row[_CONTROL_PERIOD], row[_TILT_PERIOD] = s.control_period, 1.0 / s.tilt_sample_rate
        design = None
        if lane.observer is not None:  # one design per crane, observer and sensors' rates
            design = _observer_design(crane, lane.observer, replace(s, noise_seed=0))
        beta0, beta_dot0, z0 = _start(lane, row, design)
        require(
            np.isfinite(beta0) and boom_line_side(lane.theta0, beta0) > 0,
            f"lane {i} theta0",
            "a hanging cargo clear of the boom, its target within reach",
            lane.theta0,
            "theta0",
        )
        torque = float(holding_torque(beta0, lane.theta0, crane))
        row[_BETA0], row[_BETA_DOT0], row[_THETA0] = beta0, beta_dot0, lane.theta0
        row[_HOLD0], row[_TORQUE0] = torque / g, torque
        row[_Z0] = 0.0 if lane.drive == "computed_torque" else (torque / g) / row[_KI]
        row[_QB0] = quantize(beta0, s.encoder_resolution)
        row[_QC0] = quantize(lane.theta0 - beta0, s.encoder_resolution)
        ints[i] = (fb.delay_steps, lane.drive == "computed_torque", design is not None, 1)
        if design is not None:
            ints[i, _OBSERVER_M] = design.m
            designs[i] = (design, z0)
    m = max(int(ints[:, _OBSERVER_M].max()), 1)
    observer = dict(
        obs_ad=np.zeros((n, N_STATES, N_STATES)),
        obs_c=np.zeros((n, N_MEASUREMENTS, N_STATES)),
        obs_c0=np.zeros((n, N_MEASUREMENTS)),
        obs_gain=np.zeros((n, m, N_STATES, N_MEASUREMENTS)),
        obs_e=np.zeros((n, N_ESTIMATE, N_STATES)),
        obs_z0=np.zeros((n, N_STATES)),
    )
    for i, (design, z0) in designs.items():
        observer["obs_ad"][i], observer["obs_c"][i], observer["obs_c0"][i] = (
            design.ad,
            design.c,
            design.c0,
        )
        observer["obs_gain"][i, : design.m] = design.gains
        observer["obs_e"][i], observer["obs_z0"][i] = design.e, z0
    return dict(plant=plant, ct=ct, par=par, ints=ints, **observer)


@functools.lru_cache(maxsize=64)
def _observer_design(crane, spec, sensors):
    """``experiment_observer``, made once for lanes that differ only in their noise seed."""
    return experiment_observer(crane, spec, sensors)


def _start(lane: ExperimentLane, row, design):
    """(beta0, beta_dot0, the observer's stored estimate): the boom on the law's reference at
    rest, as ``ExperimentDiagram.initial_context`` starts it: with the raw rebuild the law sees
    a level ship; with an observer it sees the observer's estimate corrected with the
    encoders' readings of the start (the tilt sensor has read nothing), from a first guess at
    the nominal luff angle, then at the boom angle that gives (the diagram's two passes)."""
    b = lane.crane.boom
    res = lane.sensors.encoder_resolution
    delayed = (lane.theta0, 0.0, 0.0)
    roll = (0.0, 0.0, 0.0)
    beta0, z0 = b.luff_angle, None
    for _ in range(1 if design is None else 2):
        if design is not None:  # the observer at beta0, corrected with the readings there
            z0 = design.initial_state(lane.theta0, beta0)
            y = (quantize(beta0, res), quantize(lane.theta0 - beta0, res), 0.0)
            prior, out = np.empty(N_STATES), np.empty(N_STATES)
            gain = design.gains[design.m - 1]
            observer_update(z0, y, gain, design.ad, design.c, design.c0, prior, out)
            est = observer_estimate(out, design.e)
            roll = (est[2], est[3], 0.0)
        with np.errstate(invalid="ignore"):  # out of reach: NaN, refused by the caller
            beta0, beta_dot0, _ = feedback_boom_reference(
                delayed, roll, row[_X0], row[_KL], b.pivot_distance, b.pivot_angle, b.length
            )
        if not np.isfinite(beta0):
            break
    if design is not None:
        z0 = design.initial_state(lane.theta0, beta0)
    return beta0, beta_dot0, z0
