"""The scale experiment's lanes: many runs of the model that predicts the experiment
(``builders.build_scale_experiment`` with the experiment's computer, sensors and servo), on the
same physics functions as its Drake diagram, compiled by numba over lanes.

What a lane is: one crane on the platform (``ExperimentLane``: the scale crane with its boom
PID, the sensors, the servo, the law, the drive), stepped exactly as the diagram steps under
``EXPERIMENT_CONFIG`` (Drake's RK2, Heun's method, at fixed steps of the platform's 1 ms):

* The platform's achieved deck motion does not depend on anything on the deck, so it is
  recorded once from the diagram's own platform (``deck_record``: ``AddPlatformDeck``, every
  millisecond) and shared by all lanes. The tilt sensor's noise is each lane's own seeded
  Drake ``RandomSource``, recorded the same way (``noise_record``).
* At each step's start the discrete updates read the values held before them, as Drake's do:
  the computer's loop (every ``control_period``) reads the encoders, rebuilds the cable
  angle, feeds the delay line (``DiscreteTimeDelay``), computes the law (eqs 5.4, 5.14,
  ``kinematics.feedback_boom_reference``) and the drive's command (Drake's ``PidController``
  in volts, or ``systems.computed_torque``, eq 5.15), held by the ``ZeroOrderHold``; the
  encoders quantize (``systems.quantize``); the tilt sensor (every 1 / ``tilt_sample_rate``)
  reads its lagged, noisy roll; the deck takes its next pose.
* Between them the continuous states (the plant's [beta, theta, beta', theta'], the PID's
  integral, the servo's torque lag, the tilt sensor's lag: Drake's ``FirstOrderLowPassFilter``)
  are integrated through the servo's torque range (``Saturation``), the stick-slip friction
  (``systems.karnopp_friction`` against ``holding_torque_now``) and the plant
  (``systems.boom_cargo_accelerations``), all registered with numba and called as they are.
* With a cable-angle observer (``ExperimentLane.observer``) the loop corrects its estimate
  with the held readings (``systems.cable_observer.observer_update``, the LeafSystem's own
  step, its gain's phase from the tilt sensor's count of readings) and the law and the delay
  line take the estimate in place of the rebuilt angle and the tilt reading.
* The strike monitor (``builders.StrikeMonitor``) and the logger's 5 ms samples are the
  diagram's.

Against the diagram (``tests/test_batch_experiment.py``) the lanes agree to round-off on the
calibrated model, noise included. ``run_experiment_lanes`` returns, per lane, what
``experiment_model.outcome`` gives: the peak swing (over the run and its second half), the
boom's peak-to-peak (the same two windows) and the strike time, with the RMS swing.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from cranedrake.lanes import planar as _planar  # noqa: F401  (registers the physics it shares)
from cranedrake.lanes.experiment_inputs import (
    _BAND,
    _BETA0,
    _BETA_DOT0,
    _BREAKAWAY,
    _CLEARANCE,
    _COMPUTED_TORQUE,
    _CONTROL_PERIOD,
    _COULOMB,
    _CT_KD,
    _CT_KP,
    _G,
    _HOLD0,
    _KD,
    _KI,
    _KL,
    _KP,
    _N,
    _OBSERVED,
    _OBSERVER_M,
    _QB0,
    _QC0,
    _RESOLUTION,
    _SERVO_TAU,
    _THETA0,
    _TILT_LAG,
    _TILT_NOISE,
    _TILT_PERIOD,
    _TORQUE0,
    _TORQUE_HI,
    _TORQUE_LO,
    _X0,
    _Z0,
    LOG_PERIOD,
    OBSERVER_ARRAYS,
    STATISTICS,
    STEP,
    deck_record,
    noise_record,
    prepare,
)
from cranedrake.lanes.stepping import (
    HAVE_NUMBA,
    check_history_every,
    check_steps,
    compile_kernel,
    delayed_slot,
    held_slot,
    jitable,
    next_sample_time,
    prange,
    ring,
    ring_read,
    ring_write,
    rk2_correct,
    rk2_predict,
)
from cranedrake.lanes.stepping import pid as pid_output
from cranedrake.params._checks import require
from cranedrake.params.crane import PlanarNumbers
from cranedrake.physics.kinematics import (
    boom_clearance,
    boom_line_side,
    cargo_position,
    crossing_time,
    feedback_boom_reference,
    pivot_motion,
    tip_motion,
)
from cranedrake.systems.boom_cargo_plant import (
    boom_cargo_accelerations,
)
from cranedrake.systems.cable_observer import observer_estimate, observer_phase, observer_update
from cranedrake.systems.computed_torque import computed_torque
from cranedrake.systems.friction import holding_torque_now, karnopp_friction
from cranedrake.systems.sensors import quantize, sampled_rate

jitable(
    quantize,
    sampled_rate,
    karnopp_friction,
    holding_torque_now,
    computed_torque,
    crossing_time,
    observer_phase,
    observer_update,
    observer_estimate,
)


def _numbers(a, lane):
    return PlanarNumbers(
        a[lane, 0],
        a[lane, 1],
        a[lane, 2],
        a[lane, 3],
        a[lane, 4],
        a[lane, 5],
        a[lane, 6],
        a[lane, 7],
        a[lane, 8],
    )


def _derivatives(x, hold, e, roll, heave, sway, p, q, out):
    """The continuous states' derivatives (module docstring) into ``out``: the plant
    [beta, theta, beta', theta'], the PID's integral (its error ``e``), the servo's torque
    lag, the tilt sensor's lag."""
    g = q[_G]
    command = g * hold  # the servo's Gain on the held volts
    drive = x[5] if q[_SERVO_TAU] > 0 else command
    drive = min(max(drive, q[_TORQUE_LO]), q[_TORQUE_HI])  # Saturation
    holding = holding_torque_now((x[0], x[1]), (x[2], x[3]), roll, heave, sway, p)
    net = drive + karnopp_friction(x[2], drive, holding, q[_BREAKAWAY], q[_COULOMB], 0.0, q[_BAND])
    bdd, tdd = boom_cargo_accelerations((x[0], x[1]), (x[2], x[3]), roll, heave, net, p, sway)
    out[0] = x[2]
    out[1] = x[3]
    out[2] = bdd
    out[3] = tdd
    out[4] = e
    out[5] = (command - x[5]) / q[_SERVO_TAU] if q[_SERVO_TAU] > 0 else 0.0
    out[6] = (roll[0] - x[6]) / q[_TILT_LAG] if q[_TILT_LAG] > 0 else 0.0


def _step(x, xa, k1, k2, dt, hold, e, roll, heave, sway, p, q):
    """One step of Drake's RungeKutta2Integrator (Heun) of size ``dt``:
    xa = x + dt k1, x <- xa + (dt/2 k2 - dt/2 k1)."""
    _derivatives(x, hold, e, roll, heave, sway, p, q, k1)
    rk2_predict(x, k1, dt, xa)
    _derivatives(xa, hold, e, roll, heave, sway, p, q, k2)
    rk2_correct(x, xa, k1, k2, dt)


def _lane(
    lane,
    horizon,
    h,
    log_period,
    decimate,
    deck,
    noise,
    plant,
    ct,
    par,
    ints,
    obs,
    out_stats,
    out_theta,
    out_beta,
):
    """Step one lane (module docstring) and write its statistics and history. The event
    times are Drake's (k P in floating point, for each period P): where a tilt reading falls
    an ulp off the platform's millisecond, it is taken in that order, with the step between."""
    p = _numbers(plant, lane)
    pc = _numbers(ct, lane)
    q = par[lane]
    n = ints[lane, _N]
    use_ct = ints[lane, _COMPUTED_TORQUE] == 1
    # The cable-angle observer (``systems.CableAngleObserver``): its stored estimate, the roll
    # readings it has seen and its gain's phase.
    observed = ints[lane, _OBSERVED] == 1
    obs_m = ints[lane, _OBSERVER_M]
    ad, oc, oc0, og, oe, oz0 = obs
    z = oz0[lane].copy()
    zp = np.empty(z.shape[0])
    zc = np.empty(z.shape[0])
    seen = 0
    since = obs_m - 1.0
    loop_period = q[_CONTROL_PERIOD]
    tilt_period = q[_TILT_PERIOD]
    still = (0.0, 0.0, 0.0)
    line = ring(n, q[_THETA0])
    x = np.empty(7)
    x[0] = q[_BETA0]
    x[1] = q[_THETA0]
    x[2] = q[_BETA_DOT0]
    x[3] = 0.0
    x[4] = q[_Z0]
    x[5] = q[_TORQUE0]
    x[6] = 0.0
    hold = q[_HOLD0]
    qb = qb_prev = q[_QB0]
    qc = qc_prev = q[_QC0]
    a = a_prev = 0.0  # the tilt sensor's last two readings
    loops = 0  # the loop's updates so far (the delay line's samples)
    readings = 0  # the tilt sensor's
    decks = 0  # the deck's: its output is deck[decks]
    xa = np.empty(7)
    k1 = np.empty(7)
    k2 = np.empty(7)
    peak = peak_late = 0.0
    beta_lo = beta_hi = x[0]
    late_lo = late_hi = 0.0
    late_count = 0
    total_sq = 0.0
    count = 0
    samples = 0
    strike = np.nan
    last_t = 0.0
    last_side = 1.0
    unreachable = False
    t = 0.0
    e = 0.0  # the PID's error (none for computed torque)
    t_deck = t_loop = t_tilt = t_log = 0.0  # the next events' times
    while True:
        if t == t_log:  # the logger's sample (its publish, after the step)
            th = x[1]
            peak = max(peak, abs(th))
            total_sq += th * th
            count += 1
            beta_lo = min(beta_lo, x[0])
            beta_hi = max(beta_hi, x[0])
            if t >= horizon / 2:
                if late_count == 0:
                    late_lo = late_hi = x[0]
                peak_late = max(peak_late, abs(th))
                late_lo = min(late_lo, x[0])
                late_hi = max(late_hi, x[0])
                late_count += 1
            if decimate > 0 and samples % decimate == 0:
                out_theta[lane, samples // decimate] = th
                out_beta[lane, samples // decimate] = x[0]
            samples += 1
            t_log = next_sample_time(t, log_period)
        if t > 0.0:  # the strike monitor, after each step
            r0 = (deck[decks, 0], deck[decks, 1], deck[decks, 2])
            side = boom_line_side(x[1], r0[0] + x[0])
            struck = side <= 0.0
            if not struck and p.l * side < q[_CLEARANCE]:
                h0 = (deck[decks, 3], deck[decks, 4], deck[decks, 5])
                s0 = (deck[decks, 6], deck[decks, 7], deck[decks, 8])
                pivot = pivot_motion(r0, h0, p.d, p.phi, s0)
                tip = tip_motion(r0, h0, (x[0], x[2], 0.0), p.d, p.phi, p.L, s0)
                gx, gy = cargo_position(tip[0], tip[1], x[1], p.l)
                struck = boom_clearance(gx, gy, pivot[0], pivot[1], tip[0], tip[1]) < q[_CLEARANCE]
            if struck:
                strike = t
                if side <= 0.0 and last_side > 0.0:
                    strike = crossing_time(last_t, t, last_side, side)
                break
            last_t = t
            last_side = side
        if t >= horizon:
            break
        # The updates due now, each reading the values held before them (the noise's
        # unrestricted update first: the tilt reading sees its new sample).
        r0 = (deck[decks, 0], deck[decks, 1], deck[decks, 2])
        held_change = t == t_loop or t == t_tilt  # what the PID's error reads changes
        if t == t_loop:
            roll_m = (a, sampled_rate(a, a_prev, tilt_period), 0.0)
            qb_rate = sampled_rate(qb, qb_prev, loop_period)
            qc_rate = sampled_rate(qc, qc_prev, loop_period)
            cable_m = ((qc + roll_m[0]) + qb, (qc_rate + roll_m[1]) + qb_rate)
            if observed:  # the estimate of the held readings, stored
                since = observer_phase(readings > seen, since, obs_m)
                seen = readings
                gain = og[lane, int(since)]
                observer_update(z, (qb, qc, a), gain, ad[lane], oc[lane], oc0[lane], zp, zc)
                z[:] = zc
                est = observer_estimate(z, oe[lane])
                cable_m = (est[0], est[1])
                roll_m = (est[2], est[3], 0.0)
            slot = held_slot(loops, n)
            ref = feedback_boom_reference(
                ring_read(line, slot), roll_m, q[_X0], q[_KL], p.d, p.phi, p.L
            )
            if ref[0] != ref[0]:  # the law asked for a tip beyond reach
                unreachable = True
                break
            if use_ct:
                tau = computed_torque(
                    (qb, cable_m[0]),
                    (qb_rate, cable_m[1]),
                    ref,
                    roll_m,
                    still,
                    still,
                    pc,
                    q[_CT_KP],
                    q[_CT_KD],
                )
                new_hold = tau * (1.0 / q[_G])
            else:
                new_hold = pid_output(q[_KP], q[_KI], q[_KD], ref[0] - qb, ref[1] - qb_rate, x[4])
            ring_write(line, slot, cable_m[0], cable_m[1], 0.0)
            new_qb = quantize(x[0], q[_RESOLUTION])
            new_qc = quantize(x[1] - r0[0] - x[0], q[_RESOLUTION])
            qb_prev, qb = qb, new_qb
            qc_prev, qc = qc, new_qc
            hold = new_hold
            loops += 1
            t_loop = next_sample_time(t, loop_period)
        if t == t_tilt:
            seen = x[6] if q[_TILT_LAG] > 0 else r0[0]
            a_prev, a = a, seen + q[_TILT_NOISE] * noise[lane, readings]
            readings += 1
            t_tilt = next_sample_time(t, tilt_period)
        if t == t_deck:
            decks += 1
            t_deck = next_sample_time(t, h)
        # The PID's error, constant until the loop or the tilt sensor reads again.
        if held_change and not use_ct:
            slot = delayed_slot(loops - 1, n)
            roll_m = (a, sampled_rate(a, a_prev, tilt_period), 0.0)
            if observed:  # the observer's output: the stored estimate corrected, not stored
                phase = observer_phase(readings > seen, since, obs_m)
                gain = og[lane, int(phase)]
                observer_update(z, (qb, qc, a), gain, ad[lane], oc[lane], oc0[lane], zp, zc)
                est = observer_estimate(zc, oe[lane])
                roll_m = (est[2], est[3], 0.0)
            ref = feedback_boom_reference(
                ring_read(line, slot), roll_m, q[_X0], q[_KL], p.d, p.phi, p.L
            )
            e = ref[0] - qb
        r1 = (deck[decks, 0], deck[decks, 1], deck[decks, 2])
        h1 = (deck[decks, 3], deck[decks, 4], deck[decks, 5])
        s1 = (deck[decks, 6], deck[decks, 7], deck[decks, 8])
        t_next = min(min(t_deck, t_loop), min(t_tilt, horizon))
        t_next = min(t_next, t_log)
        _step(x, xa, k1, k2, t_next - t, hold, e, r1, h1, s1, p, q)
        t = t_next
    if unreachable:
        for j in range(out_stats.shape[1]):
            out_stats[lane, j] = np.nan
        return
    out_stats[lane, 0] = peak
    out_stats[lane, 1] = peak_late if late_count > 1 else np.nan
    out_stats[lane, 2] = beta_hi - beta_lo
    out_stats[lane, 3] = late_hi - late_lo if late_count > 1 else np.nan
    out_stats[lane, 4] = strike
    out_stats[lane, 5] = math.sqrt(total_sq / count)


def _all_lanes(
    horizon,
    h,
    log_period,
    decimate,
    deck,
    noise,
    plant,
    ct,
    par,
    ints,
    obs,
    out_stats,
    out_theta,
    out_beta,
):
    for lane in prange(par.shape[0]):
        _lane(
            lane,
            horizon,
            h,
            log_period,
            decimate,
            deck,
            noise,
            plant,
            ct,
            par,
            ints,
            obs,
            out_stats,
            out_theta,
            out_beta,
        )


jitable(_numbers, _derivatives, _step, _lane)
_compiled = compile_kernel(_all_lanes)


def kernel(compiled: bool = True):
    """The lane loop: compiled by numba (parallel over lanes, cached on disk), or the same
    functions interpreted (``compiled=False``, the reference and the fallback)."""
    return _compiled if (compiled and HAVE_NUMBA) else _all_lanes


@dataclass
class ExperimentBatch:
    """Per-lane statistics (``STATISTICS``, arrays over the lanes), ``unreachable`` (the law
    asked for a tip beyond reach: NaN statistics), and on request the histories ``t``,
    ``theta``, ``beta`` (lanes, samples) at the logger's samples."""

    stats: np.ndarray
    unreachable: np.ndarray
    t: np.ndarray | None = None
    theta: np.ndarray | None = None
    beta: np.ndarray | None = None

    def outcome(self, i: int) -> dict:
        """Lane ``i`` as ``experiment_model.outcome`` gives it (a strike time or None)."""
        out = {name: float(self.stats[i, j]) for j, name in enumerate(STATISTICS)}
        out["strike_time_s"] = (
            None if not np.isfinite(out["strike_time_s"]) else out["strike_time_s"]
        )
        out["unreachable"] = bool(self.unreachable[i])
        return out


def run_experiment_lanes(
    lanes, motion, horizon: float, history_every: int = 0, compiled: bool = True
) -> ExperimentBatch:
    """Run every lane for ``horizon`` seconds on the platform playing ``motion`` (module
    docstring). ``history_every`` > 0 keeps theta and beta every that many logger samples."""
    lanes = list(lanes)
    arrays = prepare(lanes)
    steps, _ = check_steps(STEP, horizon, 0.0)
    check_history_every(history_every)
    cranes = {lane.crane.boom for lane in lanes}
    require(
        len(cranes) == 1,
        "lanes' booms",
        "one boom geometry (one deck motion)",
        len(cranes),
        "crane",
    )
    periods = {(lane.sensors.control_period, 1.0 / lane.sensors.tilt_sample_rate) for lane in lanes}
    require(
        len(periods) == 1,
        "lanes' sensors",
        "one loop period and one tilt sample rate (the lanes share the platform's record)",
        sorted(periods),
        "sensors",
    )
    deck = deck_record(motion, horizon, lanes[0].crane, (*periods.pop(), LOG_PERIOD))
    noises = [noise_record(lane, motion, horizon) for lane in lanes]
    width = max(len(v) for v in noises)
    noise = np.zeros((len(lanes), width))
    for i, v in enumerate(noises):
        noise[i, : len(v)] = v
    stats = np.zeros((len(lanes), len(STATISTICS)))
    samples = int(round(horizon / LOG_PERIOD)) + 1
    kept = (samples - 1) // history_every + 1 if history_every > 0 else 1
    theta, beta = np.full((len(lanes), kept), np.nan), np.full((len(lanes), kept), np.nan)
    with np.errstate(invalid="ignore"):  # a lane beyond reach: NaN, flagged
        kernel(compiled)(
            float(horizon),
            STEP,
            LOG_PERIOD,
            int(history_every),
            deck,
            noise,
            arrays["plant"],
            arrays["ct"],
            arrays["par"],
            arrays["ints"],
            tuple(arrays[k] for k in OBSERVER_ARRAYS),
            stats,
            theta,
            beta,
        )
    result = ExperimentBatch(stats=stats, unreachable=~np.isfinite(stats[:, 0]))
    if history_every > 0:
        result.t = np.arange(kept) * history_every * LOG_PERIOD
        result.theta, result.beta = theta, beta
    return result
