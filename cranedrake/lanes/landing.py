"""Landing lanes: many landings of the reduced model (``physics.landing``) under the landing
routine (``landing.routine``), each in its own realised sea, compiled by numba over lanes
(issue 28's studies).

What a lane is: one landing (``LandingLane``: the sea, the two ships' RAO tables, the scene,
the container, the hoist and the routine), stepped exactly as ``builders.landing``'s diagram
steps when it is simulated at the lanes' fixed step (``simulate_landing(..., step=h)``:
Drake's ``RungeKutta3Integrator`` in fixed-step mode):

* The boom tip's and the landing point's motion in the crane's plane is the four rows of
  ``builders.landing.point_motions``, summed by phasor recurrence (``lanes.stepping``); the
  diagram sums the same components with Drake's ``Sine``.
* At each step's start the routine's periodic update (every ``routine.period``) reads the gap,
  the tip's height over the deck and the winch, and steps its state: ``landing.routine.update``,
  the LeafSystem's own function. Its command (``landing.routine.command``) is evaluated at each
  of RK3's stages, as the diagram's output port is.
* The derivatives are ``physics.landing.planar_derivatives``, the LeafSystem's own; with
  the swing law (``LandingLane.swing``) also the luff's, and the tip it moves
  (``physics.landing.luff_reference``, ``luff_servo_rate``, ``luffed_tip``:
  ``systems.LandingLuff``'s), the rope's angle sampled into a delay line every sample period
  as Drake's ``DiscreteTimeDelay`` samples it (at the routine's update instants both see the
  inputs before either updates).
* The log: every ``builders.landing.LOG_PERIOD`` after the step that reaches it (before that
  instant's update, as Drake publishes), and at t = 0 before any update; the same channels as
  ``LandingRecord``, so that ``builders.landing.landing_metrics``, the diagram's own, gives each
  lane's criteria.

Against the diagram (``tests/test_landing_lanes.py``) a lane agrees to round-off on the same
step. ``run_landing_lanes`` returns each lane's metrics, and its record on request; lanes run
in chunks (``CHUNK``) so that a study's memory stays bounded.
"""

from __future__ import annotations

import math
import os
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import numpy as np

from cranedrake.builders.landing import (
    LOG_PERIOD,
    LandingRecord,
    LandingScene,
    delay_capacity,
    landing_drag,
    landing_metrics,
    landing_start,
    landing_swing_numbers,
    landing_wind,
    mean_wind,
    point_motions,
    relative_before,
    scene_offsets,
)
from cranedrake.landing.routine import (
    HEAD,
    LIFTED,
    PHASE,
    RoutineNumbers,
    command,
    routine_numbers,
    start_state,
    update,
)
from cranedrake.lanes.stepping import (
    HAVE_NUMBA,
    advance,
    commit,
    jitable,
    numba,
    phasors,
    prange,
    ring_read,
    ring_write,
    rk3_stage2,
    rk3_stage3,
    rk3_update,
    run_kernel,
    values_and_rates,
)
from cranedrake.params import require
from cranedrake.params.landing import (
    Container,
    Hoist,
    LandingNumbers,
    LandingRoutine,
    LandingSwing,
    SwingNumbers,
    landing_numbers,
)
from cranedrake.params.wind import CargoDrag, Wind
from cranedrake.physics import frames3d as _frames3d
from cranedrake.physics import hoist as _hoist
from cranedrake.physics import kinematics as _kinematics
from cranedrake.physics import landing as _landing
from cranedrake.physics import wind as _wind
from cranedrake.physics.landing import (
    bottom_gap,
    load_gate,
    luff_reference,
    luff_servo_rate,
    luffed_tip,
    planar_derivatives,
    planar_loads,
    rope_angle,
)
from cranedrake.seas.rao import RaoTable
from cranedrake.systems.scheduled_delay import steps_at
from cranedrake.units import THESIS_GRAVITY

#: The lanes' fixed step [s]: RK3 is stable to h w < 1.7 on the corners' contact (w = 100
#: rad/s for the thesis's container) and resolves a touchdown's contact (about pi / w = 30
#: ms) in a dozen steps.
STEP = 0.0025
#: Lanes run at once (a chunk's records: lanes x 19 channels x samples).
CHUNK = 16
#: The log's channels, in ``LandingRecord``'s order: state (6), loads (2), gap (2), phase,
#: command, tip (4), deck (3), boom (3: the luff, its rate, the law's reference).
CHANNELS = 22


@dataclass(frozen=True)
class LandingLane:
    """One landing (module docstring): the ``sea`` (a ``SeaState`` or its realised
    ``WaveComponents``), the ``crane`` ship's and the ``lighter``'s RAO tables, and the
    landing's settings (``builders.landing.simulate_landing``'s)."""

    sea: object
    crane: RaoTable
    lighter: RaoTable
    scene: LandingScene = LandingScene()
    container: Container = Container()
    hoist: Hoist = Hoist()
    routine: LandingRoutine = LandingRoutine()
    swing: LandingSwing | None = None
    wind: Wind | None = None
    drag: CargoDrag | None = None


#: The physics the lanes call, registered with numba as they are.
PHYSICS = (
    _hoist.pos, _hoist.one_sided_force, _hoist.rope_stiffness, _hoist.rope_frequency,
    _hoist.rope_dissipation, _landing.rope_force,
    bottom_gap, _landing.deck_force, _landing.winch_acceleration, planar_loads,
    planar_derivatives, rope_angle, luffed_tip, luff_reference, luff_servo_rate,
    _kinematics.tip_from_pivot, _kinematics.reach_ratio, _kinematics.luff_for_tip_x,
    _kinematics.feedback_tip_target, _kinematics.law_motion, _kinematics.law_view,
    _kinematics.cancelling_luff, _kinematics.feedback_boom_reference,
    _frames3d.add, _frames3d.sub, _frames3d.scale, _frames3d.dot, _frames3d.rot_y,
    _wind.cargo_air_force, steps_at, _landing.load_gate,
)  # fmt: skip
jitable(*PHYSICS)


def _plant(a, lane):
    return LandingNumbers(
        a[lane, 0], a[lane, 1], a[lane, 2], a[lane, 3], a[lane, 4], a[lane, 5], a[lane, 6],
        a[lane, 7], a[lane, 8], a[lane, 9], a[lane, 10], a[lane, 11], a[lane, 12],
        a[lane, 13], a[lane, 14],
    )  # fmt: skip


def _released(line, j, n, cap, length, sw):
    """The delay line's output (theta, theta') after its update ``j``: the sample of n updates
    before (``DiscreteTimeDelay``), or with a scaled delay (``sw.delay_length`` > 0) of
    ``steps_at`` the paid-out ``length`` (``ScheduledDelayLine``); ``line`` holds ``cap`` + 1
    samples, update j's in row j mod (cap + 1)."""
    back = n if sw.delay_length <= 0.0 else steps_at(length, sw.delay_length, n, cap)
    r = ring_read(line, (j - back) % (cap + 1))
    return (r[0], r[1])


def _air(m):
    """The air's velocity at the cargo (w_x, w_z): the motion rows 6 and 7 where the lane has a
    wind (``m`` then has 8 rows), else still air."""
    if m.shape[0] > 6:
        return (m[6, 0], m[7, 0])
    return (0.0, 0.0)


def _swing(a, lane):
    return SwingNumbers(
        a[lane, 0], a[lane, 1], a[lane, 2], a[lane, 3], a[lane, 4], a[lane, 5], a[lane, 6],
        a[lane, 7], a[lane, 8], a[lane, 9], a[lane, 10], a[lane, 11], a[lane, 12],
    )  # fmt: skip


def _routine(a, lane):
    return RoutineNumbers(
        int(a[lane, 0]), a[lane, 1], a[lane, 2], a[lane, 3], a[lane, 4], a[lane, 5],
        int(a[lane, 6]), int(a[lane, 7]), int(a[lane, 8]), int(a[lane, 9]), a[lane, 10],
        a[lane, 11], int(a[lane, 12]), a[lane, 13] > 0.5, a[lane, 14], a[lane, 15],
        a[lane, 16], a[lane, 17], a[lane, 18],
    )  # fmt: skip


def _inputs(m, o, lane, x, delayed, sw, gate, tip, deck, rel):
    """The tip [x, y, x', y'], the deck [y_D, y_D', x_D'] and the tip over the deck [r, r']
    from the motion rows' values and rates ``m`` (rows, 2; ``values_and_rates`` at the
    phasors of the instant: 4 rows without the swing law, 6 with it)
    (``builders.landing.build_landing``'s AffineSystems and, with the law,
    ``systems.LandingLuff`` at the state ``x`` and the ``delayed`` rope angle). Returns the
    luff's rate and reference."""
    tip[0] = o[lane, 0] + m[0, 0]
    tip[1] = o[lane, 1] + m[1, 0]
    tip[2] = m[0, 1]
    tip[3] = m[1, 1]
    deck[0] = o[lane, 2] + m[3, 0]
    deck[1] = m[3, 1]
    deck[2] = m[2, 1]
    rate = 0.0
    if sw.on > 0.5:
        roll = (m[4, 0], m[4, 1])
        ref, ref_rate = luff_reference(delayed, roll, (m[5, 0], m[5, 1]), x[4], sw, gate)
        rate = luff_servo_rate(x[6], ref, ref_rate, sw)
        t = luffed_tip((tip[0], tip[1], tip[2], tip[3]), roll, x[6], rate, sw)
        for j in range(4):
            tip[j] = t[j]
        rel[0] = tip[1] - deck[0]
        rel[1] = tip[3] - deck[1]
        return rate, ref
    rel[0] = (o[lane, 1] - o[lane, 2]) + (m[1, 0] - m[3, 0])
    rel[1] = m[1, 1] - m[3, 1]
    return rate, x[6]


def _derivatives(x, tip, deck, u, p, rate, air, out):
    d = planar_derivatives(
        (x[0], x[1], x[2], x[3], x[4], x[5]), (tip[0], tip[1], tip[2], tip[3]),
        (deck[0], deck[1], deck[2]), u, p, air,
    )  # fmt: skip
    for j in range(6):
        out[j] = d[j]
    out[6] = rate


def _log(logs, lane, i, x, tip, deck, s, u, p, rate, ref):
    """Sample ``i`` of the lane's record (``CHANNELS``); ``u`` the command in force, ``rate``
    and ``ref`` the luff's rate and reference."""
    row = logs[lane]
    for j in range(6):
        row[j, i] = x[j]
    state = (x[0], x[1], x[2], x[3], x[4], x[5])
    loads = planar_loads(state, (tip[0], tip[1], tip[2], tip[3]), (deck[0], deck[1], deck[2]), p)
    row[6, i] = loads[2]
    row[7, i] = loads[5]
    row[8, i] = bottom_gap(x[1], p.height, deck[0])
    row[9, i] = x[3] - deck[1]
    row[10, i] = s[PHASE]
    row[11, i] = u
    for j in range(4):
        row[12 + j, i] = tip[j]
    for j in range(3):
        row[16 + j, i] = deck[j]
    row[19, i] = x[6]
    row[20, i] = rate
    row[21, i] = ref


def _lane(lane, steps, h, update_every, sample_every, log_every, c_re, c_im, omega, o, plant,
          routine, swing, delay_steps, capacity, rows, phi0, x0, state, logs, stop_after, kept,
          flags):  # fmt: skip
    p = _plant(plant, lane)
    q = _routine(routine, lane)
    sw = _swing(swing, lane)
    n = delay_steps[lane]
    cap = capacity[lane]
    # the rope's angle delayed (Drake's DiscreteTimeDelay, or ScheduledDelayLine's shift
    # register), full of the start's angle (the mean wind's deflection)
    line = np.zeros((cap + 1, 3))
    for i in range(cap + 1):
        line[i, 0] = phi0[lane]
    j = 0  # the delay line's last update
    gate = 1.0  # the load cell's gate on the law's feedback (the rope holds the cargo)
    ncomp = omega.shape[1]
    z_re, z_im, half_re, half_im = phasors(omega, lane, h)
    zs_re, zs_im = np.empty((3, ncomp)), np.empty((3, ncomp))
    x = x0[lane].copy()
    s = state[lane]
    tip, deck, rel = np.empty(4), np.empty(3), np.empty(2)
    m = np.empty((rows[lane], 2))
    k1, k2, k3, xs = np.empty(7), np.empty(7), np.empty(7), np.empty(7)
    delayed = _released(line, j, n, cap, x[4], sw)
    values_and_rates(c_re, c_im, omega, z_re, z_im, lane, m)
    rate, ref = _inputs(m, o, lane, x, delayed, sw, gate, tip, deck, rel)
    _log(logs, lane, 0, x, tip, deck, s, command(s, rel[1], q), p, rate, ref)
    kept[lane] = steps // log_every + 1
    lifted_at = -1.0
    for k in range(steps):
        # tip, deck and rel hold the inputs at t = k h (the last step's third stage)
        advance(z_re, z_im, half_re, half_im, zs_re, zs_im)
        if k % update_every == 0:
            update(s, k * h, bottom_gap(x[1], p.height, deck[0]), rel[0], x[4], x[5], q)
        if sw.on > 0.5 and k % sample_every == 0:
            # the delay line's update at t_k (with the routine's: both see the inputs before
            # either), then the inputs again with the sample it releases
            j = k // sample_every
            theta, theta_rate = rope_angle(x[0], x[1], x[2], x[3], tip[0], tip[1], tip[2],
                                           tip[3])  # fmt: skip
            loads = planar_loads((x[0], x[1], x[2], x[3], x[4], x[5]),
                                 (tip[0], tip[1], tip[2], tip[3]), (deck[0], deck[1], deck[2]),
                                 p)  # fmt: skip
            gate = load_gate(loads[2], sw.gate_tension)
            ring_write(line, j % (cap + 1), theta, theta_rate, 0.0)
            delayed = _released(line, j, n, cap, x[4], sw)
            rate, ref = _inputs(m, o, lane, x, delayed, sw, gate, tip, deck, rel)
            if rate != rate:  # the law asked for a tip beyond the boom's reach
                flags[lane] = 1.0
                kept[lane] = k // log_every + 1
                break
        _derivatives(x, tip, deck, command(s, rel[1], q), p, rate, _air(m), k1)
        rk3_stage2(x, k1, h, xs)
        values_and_rates(c_re, c_im, omega, zs_re[1], zs_im[1], lane, m)
        delayed = _released(line, j, n, cap, xs[4], sw)
        rate, ref = _inputs(m, o, lane, xs, delayed, sw, gate, tip, deck, rel)
        _derivatives(xs, tip, deck, command(s, rel[1], q), p, rate, _air(m), k2)
        rk3_stage3(x, k1, k2, h, xs)
        values_and_rates(c_re, c_im, omega, zs_re[2], zs_im[2], lane, m)  # at t + h
        delayed = _released(line, j, n, cap, xs[4], sw)
        rate, ref = _inputs(m, o, lane, xs, delayed, sw, gate, tip, deck, rel)
        _derivatives(xs, tip, deck, command(s, rel[1], q), p, rate, _air(m), k3)
        rk3_update(x, k1, k2, k3, h)
        commit(z_re, z_im, zs_re, zs_im)
        if sw.on > 0.5:  # the tip at t + h from the state there (the stage's at its estimate)
            delayed = _released(line, j, n, cap, x[4], sw)
            rate, ref = _inputs(m, o, lane, x, delayed, sw, gate, tip, deck, rel)
        u = command(s, rel[1], q)  # at t + h: the log's, as the diagram's output port gives it
        if (k + 1) % log_every == 0:
            i = (k + 1) // log_every
            _log(logs, lane, i, x, tip, deck, s, u, p, rate, ref)
            if stop_after >= 0.0:  # the transfer is over: stop this long after it
                if lifted_at < 0.0 and int(s[PHASE]) == LIFTED:
                    lifted_at = (k + 1) * h
                if lifted_at >= 0.0 and (k + 1) * h >= lifted_at + stop_after:
                    kept[lane] = i + 1
                    break


def _all_lanes(steps, h, update_every, sample_every, log_every, c_re, c_im, omega, o, plant,
               routine, swing, delay_steps, capacity, rows, phi0, x0, state, logs, stop_after, kept,
               flags):  # fmt: skip
    for lane in prange(plant.shape[0]):
        _lane(lane, steps, h, update_every, sample_every, log_every, c_re, c_im, omega, o, plant,
              routine, swing, delay_steps, capacity, rows, phi0, x0, state, logs, stop_after, kept,
              flags)  # fmt: skip


jitable(_plant, _released, _air, _routine, _swing, _inputs, _derivatives, _log, _lane)
#: The kernel compiled serially and releasing the GIL, its lanes split over threads
#: (``run_landing_lanes``): numba's parallel compile of this kernel (the routine's
#: least-squares fit inside) takes 35 s against 15 s serial, measured.
_compiled = (
    numba.njit(cache=True, nogil=True, fastmath={"reassoc", "contract", "arcp"})(_all_lanes)
    if HAVE_NUMBA
    else None
)


def kernel(compiled: bool = True):
    """The lane loop: compiled by numba (cached on disk; the lanes split over threads), or
    the same functions interpreted (``compiled=False``, the reference and the fallback)."""
    return _compiled if (compiled and HAVE_NUMBA) else _all_lanes


def _run_split(run, lanes: int, compiled: bool) -> None:
    """``run(lo, hi)`` over the lanes split into one slice a core (compiled: the kernel
    releases the GIL), or in one call (interpreted)."""
    parts = min(lanes, os.cpu_count() or 1) if (compiled and HAVE_NUMBA) else 1
    bounds = np.linspace(0, lanes, parts + 1).astype(int)
    if parts == 1:
        run(0, lanes)
        return
    with ThreadPoolExecutor(max_workers=parts) as pool:
        for f in [pool.submit(run, lo, hi) for lo, hi in zip(bounds[:-1], bounds[1:])]:
            f.result()


def _whole(value: float, h: float, name: str) -> int:
    n = value / h
    require(
        abs(n - round(n)) < 1e-9 and round(n) >= 1,
        name,
        f"a whole number of the lanes' step ({h:g} s)",
        value,
    )
    return int(round(n))


def prepare(lanes, h: float) -> dict:
    """The kernel's arrays for ``lanes`` (module docstring)."""
    g = THESIS_GRAVITY
    motions = [point_motions(lane.sea, lane.crane, lane.lighter, lane.scene) for lane in lanes]
    winds = [landing_wind(lane.wind, lane.scene) for lane in lanes]
    width = max(m[1].size + (0 if w is None else w.omega.size)
                for m, w in zip(motions, winds, strict=True))  # fmt: skip
    n = len(lanes)
    c = np.zeros((n, 8, width), complex)  # the sea's rows, then the wind's after its components
    rows = np.full(n, 4, dtype=np.int64)
    phi0 = np.zeros(n)
    omega = np.zeros((n, width))
    offsets = np.zeros((n, 3))
    plant = np.zeros((n, len(LandingNumbers._fields)))
    routine = np.zeros((n, len(RoutineNumbers._fields)))
    swing = np.zeros((n, len(SwingNumbers._fields)))
    delay_steps = np.ones(n, dtype=np.int64)
    capacity = np.ones(n, dtype=np.int64)
    x0 = np.zeros((n, 7))
    numbers = [routine_numbers(lane.routine, lane.hoist, lane.container.mass * g) for lane in lanes]
    state = np.zeros((n, HEAD + max(q.window for q in numbers)))
    periods, samples = set(), set()
    for i, (lane, (ci, wi), q, air) in enumerate(zip(lanes, motions, numbers, winds,
                                                       strict=True)):  # fmt: skip
        c[i, :6, : wi.size], omega[i, : wi.size] = ci, wi
        if lane.swing is not None:
            rows[i] = 6
        if air is not None:
            c[i, 6:, wi.size : wi.size + air.omega.size] = air.c
            omega[i, wi.size : wi.size + air.omega.size] = air.omega
            rows[i] = 8
        offsets[i] = scene_offsets(lane.scene)
        p = landing_numbers(lane.container, lane.hoist, g,
                            landing_drag(lane.wind, lane.drag, lane.container))  # fmt: skip
        plant[i] = p
        routine[i] = [float(v) for v in q]
        sw = landing_swing_numbers(lane.swing, lane.scene, lane.container)
        swing[i] = sw
        if lane.swing is not None:
            delay_steps[i] = lane.swing.feedback.delay_steps
            capacity[i] = delay_capacity(lane.swing, lane.scene, lane.container)
            samples.add(lane.swing.feedback.sample_period)
        start = landing_start(ci, wi, lane.scene, lane.container, p, sw, mean_wind(air))
        x0[i, :6], x0[i, 6], phi0[i] = start.state, start.luff, start.rope_angle
        s0 = start_state(q, relative_before(ci, wi, lane.scene, lane.routine, lane.hoist,
                                            p.mass * g, start.tip_offset))  # fmt: skip
        state[i, : s0.size] = s0
        periods.add(lane.routine.period)
    require(len(periods) == 1, "lanes' routine periods", "one period", sorted(periods))
    require(len(samples) <= 1, "lanes' swing-law sample periods", "one period", sorted(samples))
    sample_every = _whole(samples.pop(), h, "swing.feedback.sample_period") if samples else 1
    return {
        "c_re": np.ascontiguousarray(c.real), "c_im": np.ascontiguousarray(c.imag),
        "omega": omega, "offsets": offsets, "plant": plant, "routine": routine,
        "swing": swing, "delay_steps": delay_steps, "capacity": capacity, "rows": rows,
        "phi0": phi0, "x0": x0, "state": state,
        "update_every": _whole(periods.pop(), h, "routine.period"),
        "sample_every": sample_every, "log_every": _whole(LOG_PERIOD, h, "LOG_PERIOD"),
    }  # fmt: skip


def records(logs: np.ndarray, kept, swings) -> list:
    """Each lane's log, its first ``kept`` samples, as a ``LandingRecord`` (without its
    metrics); the boom's channels where the lane has a swing law (``swings``: a flag each)."""
    out = []
    for log, n, swing in zip(logs, kept, swings, strict=True):
        log = log[:, : int(n)]
        out.append(
            LandingRecord(
                t=np.arange(log.shape[1]) * LOG_PERIOD, state=log[0:6], loads=log[6:8],
                gap=log[8:10], phase=log[10], command=log[11], tip=log[12:16],
                deck=log[16:19], boom=log[19:22] if swing else None,
            )
        )  # fmt: skip
    return out


def run_landing_lanes(
    lanes, horizon: float, h: float = STEP, compiled: bool = True, keep: bool = False,
    progress=None, stop_after_lifted: float | None = None,
):  # fmt: skip
    """Run every lane for ``horizon`` seconds (module docstring), ``CHUNK`` at a time, or
    (``stop_after_lifted``) until that long [s] after its cargo is lifted clear (its record
    ends there: nothing of the transfer happens later). Returns each lane's metrics
    (``landing_metrics``), and with ``keep`` also its ``LandingRecord`` (metrics attached).
    ``progress(done, total)`` is called after each chunk."""
    lanes = list(lanes)
    require(len(lanes) >= 1, "lanes", "at least one LandingLane", len(lanes))
    require(math.isfinite(horizon) and 0 < horizon <= 3600, "horizon", "in (0, 3600] s", horizon)
    steps = _whole(horizon, h, "horizon")
    if stop_after_lifted is not None:
        require(math.isfinite(stop_after_lifted) and stop_after_lifted >= 0,
                "stop_after_lifted", ">= 0 s, or None", stop_after_lifted)  # fmt: skip
    stop = -1.0 if stop_after_lifted is None else float(stop_after_lifted)
    out, kept = [], []
    for start in range(0, len(lanes), CHUNK):
        chunk = lanes[start : start + CHUNK]
        a = prepare(chunk, h)
        samples = steps // a["log_every"] + 1
        logs = np.zeros((len(chunk), CHANNELS, samples))
        lengths = np.zeros(len(chunk), dtype=np.int64)
        flags = np.zeros(len(chunk))

        def run(lo, hi, a=a, logs=logs, lengths=lengths, flags=flags):
            run_kernel(
                kernel(compiled), steps, float(h), a["update_every"], a["sample_every"],
                a["log_every"],
                *(a[k][lo:hi] for k in ("c_re", "c_im", "omega", "offsets", "plant", "routine",
                                         "swing", "delay_steps", "capacity", "rows", "phi0", "x0",
                                         "state")),
                logs[lo:hi], stop, lengths[lo:hi], flags[lo:hi],
            )  # fmt: skip

        _run_split(run, len(chunk), compiled)
        swings = [lane.swing is not None for lane in chunk]
        for lane, rec, flag in zip(chunk, records(logs, lengths, swings), flags, strict=True):
            rec.metrics = landing_metrics(rec, lane.container, lane.hoist)
            if lane.swing is not None:  # the law asked for a tip beyond reach: ended there
                rec.metrics["unreachable"] = bool(flag)
            out.append(rec.metrics)
            if keep:
                kept.append(rec)
        if progress is not None:
            progress(len(out), len(lanes))
    return (out, kept) if keep else out
