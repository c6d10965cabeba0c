"""The batch engine for the crane in three dimensions: many runs of the slewing, luffing crane
with its spherical cargo at once, on the 3-D diagram's own physics functions, compiled by numba
over lanes (``cranedrake.lanes.planar`` is the planar crane's; both step through
``lanes.stepping``: the ship-motion recurrence, Drake's RK3 stages, the delay rings, the PID).
The lanes' inputs (``Lane3d``, ``prepare``) are in ``lanes.crane3d_inputs``.

A lane (``Lane3d``) is one scenario: a ``params.Crane3d`` (its cable, slew angle, limits and
servos), the ship's motion at the crane in six degrees of freedom (``seas.MotionComponents``
in the crane's convention, or the thesis's harmonics), the laws (``params.SwingFeedback``:
the luff law on the in-plane angle, the slew law on the out-of-plane angle, either None; or
None for the uncontrolled crane held by its servos at the operator's slew and luff), and the
released cable angles (theta0, phi0). The operator holds the slew, the luff and the hoist
(no moves: a batch studies a crane at work at one radius and one cable length).

Every lane is stepped as ``build_crane3d_diagram`` steps under Drake's RK3 at fixed steps of
the sample period h (``simulator_config("runge_kutta3", h, None)``):

* the two delay lines (Drake's ``DiscreteTimeDelay``) update at each sample instant with the
  plant's [theta, theta', theta''] and [phi_c, phi_c', phi_c''];
* the laws (``kinematics3d.swing_references``), each drive's rate limiter
  (r' = sat(x' + K (x - r), +-w_max), K = 5 w0), its PID (Drake's ``PidController``, or with a
  torque limit the saturated PID with back-calculation anti-windup of
  ``builders.crane3d_parts``, ``stepping.saturate``) and the plant
  (``systems.crane3d_accelerations``) are the diagram's, the functions registered with numba,
  not copied;
* the start is ``Crane3dDiagram.initial_context``; the strike check is the diagram monitor's
  (``kinematics3d.strike_geometry``, ``kinematics.crossing_time``).

Outputs per lane (``Batch3dResult``): each plane's peak, significant (2 sigma) and RMS swing,
each drive's travel, rate peak, torque change and the seconds its rate and its torque demand
spent beyond their limits (as ``builders.crane3d_parts.saturation_times`` counts them), the smallest
cargo-to-boom distance and the strike time; a lane whose law asked for a tip beyond reach is
flagged (``unreachable``), NaN from then on.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from cranedrake.lanes import stationary
from cranedrake.lanes.crane3d_inputs import _MOTION, Lane3d, prepare
from cranedrake.lanes.kinds import LaneKind
from cranedrake.lanes.stepping import (
    HAVE_NUMBA,
    SENSED,
    WIND_ROWS,
    accumulate_tip,
    advance,
    check_steps,
    commit,
    compile_kernel,
    delayed_slot,
    dof,
    held_slot,
    jitable,
    phasors,
    prange,
    ring_from,
    ring_read,
    ring_write,
    rk3_stage2,
    rk3_stage3,
    rk3_update,
    run_kernel,
    sample_period_of,
    saturate,
    tip_statistics,
)
from cranedrake.lanes.stepping import pid as pid_output
from cranedrake.metrics import significant_from_sums
from cranedrake.params.crane3d import Crane3dNumbers
from cranedrake.params.mru import reading_error, reading_noise, splitmix64
from cranedrake.physics import frames3d as f3
from cranedrake.physics import kinematics3d as k3
from cranedrake.physics.kinematics import boom_clearance, crossing_time, law_motion
from cranedrake.physics.wind import cargo_air_force
from cranedrake.systems.crane3d_plant import (
    _boom_inertia,
    accelerations_from_terms,
    crane3d_accelerations_in,
    crane3d_terms,
    solve_spd,
)
from cranedrake.systems.rate_limiter import priority_demands, priority_rates
from cranedrake.systems.swing_feedback3d import MISS_TOLERANCE

#: The 3-D physics the kernel calls, registered with numba and called as they are.
PHYSICS = (
    f3.add,
    f3.sub,
    f3.scale,
    f3.dot,
    f3.cross,
    f3.rot_x,
    f3.rot_y,
    f3.rot_z,
    f3.ship_frame,
    f3.rotate,
    f3.ship_point,
    k3.pivot_offset,
    k3.boom_axes,
    k3.boom_frame,
    k3.boom_point,
    k3.cable_direction,
    k3.cable_frame,
    k3.swing_heading,
    k3.swing_targets,
    k3.swing_centre,
    law_motion,
    k3.law_ship,
    k3.boom_reference_3d,
    k3.swing_references,
    k3.strike_geometry_in,
    k3.boom_points_in,
    solve_spd,
    _boom_inertia,
    cargo_air_force,
    crane3d_terms,
    crane3d_accelerations_in,
    accelerations_from_terms,
    boom_clearance,
    crossing_time,
    significant_from_sums,
    priority_demands,
    priority_rates,
    splitmix64,
    reading_noise,
    reading_error,
)
jitable(*PHYSICS)

#: The per-lane statistics, in the kernel's column order.
STATISTICS = (
    "peak_theta",
    "significant_theta",
    "rms_theta",
    "peak_phi",
    "significant_phi",
    "rms_phi",
    "luff_travel",
    "peak_luff_rate",
    "slew_travel",
    "peak_slew_rate",
    "peak_luff_torque_change",
    "peak_slew_torque_change",
    "luff_rate_saturated_s",
    "luff_torque_saturated_s",
    "slew_rate_saturated_s",
    "slew_torque_saturated_s",
    "min_boom_clearance",
    "strike_time",
    "significant_tip_heave",
    "significant_tip_heave_rate",
    "significant_cargo_excursion",
    "significant_luff_rate",
    "significant_slew_rate",
    "peak_command_rate_over_limit",
)


@dataclass
class Batch3dResult:
    """Per-lane statistics (``STATISTICS``), ``unreachable``, and the decimated histories
    ``t`` (k,), ``theta``, ``phi``, ``sigma``, ``beta`` (lanes, k) when asked for."""

    stats: np.ndarray
    unreachable: np.ndarray
    t: np.ndarray | None = None
    theta: np.ndarray | None = None
    phi: np.ndarray | None = None
    sigma: np.ndarray | None = None
    beta: np.ndarray | None = None

    def __getattr__(self, name):
        if name in STATISTICS:
            return self.stats[:, STATISTICS.index(name)]
        raise AttributeError(name)

    def statistics(self) -> np.ndarray:
        return self.stats

    @classmethod
    def from_statistics(cls, stats: np.ndarray) -> Batch3dResult:
        """From the kernel's (lanes, len(STATISTICS)) array."""
        return cls(stats=stats, unreachable=~np.isfinite(stats[:, 0]))


def _drive(ref, x, xd, z, r, gains, rate_limit, torque_limit, gain_k):
    """One drive (``builders.crane3d.AddDrive``): (torque, z', r', rate demand, torque demand)
    from the reference (x, x', x''), the axis's state (x, x'), the PID integrator z and the
    rate limiter's state r."""
    if rate_limit < math.inf:
        demand = gain_k * (ref[0] - r) + ref[1]
        limited = min(max(demand, -rate_limit), rate_limit)
        d0, d1, r_dot = r, limited, limited
    else:
        demand = ref[1]
        d0, d1, r_dot = ref[0], ref[1], 0.0
    kp, ki, kd, back = gains
    u = pid_output(kp, ki, kd, d0 - x, d1 - xd, z)
    if torque_limit < math.inf:
        saturated, z_dot = saturate(u, torque_limit, back, d0 - x)
        return saturated, z_dot, r_dot, demand, u
    return u, d0 - x, r_dot, demand, u


def _terms(x, ship, yaw, hoist, p, wind):
    """The plant's (M, b) at the lane's state ``x`` in the ``wind`` (``crane3d_terms``)."""
    q, v = (x[0], x[1], x[2], x[3]), (x[4], x[5], x[6], x[7])
    return crane3d_terms(q, v, ship, yaw, hoist, p, wind)


def _references(ship, held_in, held_out, hoist, p, law, level):
    """(slew, luff, miss, slew_f, luff_f): ``_law_references`` on the ship as the laws see it
    and, for a saturation-aware law (law[18]), on the ``level`` ship (w = 0: the feedback's
    part, ``systems.rate_limiter``); the first two again otherwise."""
    slew, luff, miss = _law_references(ship, held_in, held_out, hoist, p, law)
    if law[18]:
        slew_f, luff_f, _ = _law_references(level, held_in, held_out, hoist, p, law)
        return slew, luff, miss, slew_f, luff_f
    return slew, luff, miss, slew, luff


def _law_references(ship, held_in, held_out, hoist, p, law):
    """The laws' (slew, luff) references and the tip's miss (``kinematics3d.swing_references``)
    on the ship as the laws see it, ``ship`` (``_law_frame``), from the delayed samples; the
    operator's angles for the held crane. ``law``: ``_constants``'s. They
    depend on no state, so the sample instant's evaluation is the last step's third stage's
    (the same samples, released then and held now, in the same frame): the lane carries it
    over."""
    controlled, slew_free, luff_free, k, k_s, sigma_c, beta_c = law[:7]
    slew_c, luff_c = (sigma_c, 0.0, 0.0), (beta_c, 0.0, 0.0)
    if controlled:
        zero = (0.0, 0.0, 0.0)
        return k3.swing_references(
            ship,
            hoist[0],
            slew_c,
            luff_c,
            held_in if luff_free else zero,
            held_out if slew_free else zero,
            k,
            k_s,
            slew_free,
            luff_free,
            p.d,
            p.phi,
            p.L,
            law[9],
        )
    return slew_c, luff_c, 0.0


def _aware_drive(ref, ref_f, x, xd, z, r_f, r_c, gains, rate_limit, torque_limit, gain_k):
    """The saturation-aware drive (``builders.crane3d_parts.AddDrive`` with a feedback
    reference): (torque, z', r_f', r_c', the feedback's rate demand, torque demand) from the
    law's reference and its feedback part (``systems.rate_limiter``), the axis's state, the
    PID integrator z and the two limiters' states."""
    d_f, d_c = priority_demands(ref_f, ref, r_f, r_c, gain_k)
    v_f, v_c = priority_rates(d_f, d_c, rate_limit)
    d0, d1 = r_f + r_c, v_f + v_c
    kp, ki, kd, back = gains
    u = pid_output(kp, ki, kd, d0 - x, d1 - xd, z)
    if torque_limit < math.inf:
        saturated, z_dot = saturate(u, torque_limit, back, d0 - x)
        return saturated, z_dot, v_f, v_c, d_f, u
    return u, d0 - x, v_f, v_c, d_f, u


def _axis(ref, ref_f, x, j, gains, rate_limit, torque_limit, law):
    """Drive j's (0 slew, 1 luff) (torque, z', r', r_c', rate demand, torque demand) under the
    law's reference ``ref`` and its feedback part ``ref_f``: the saturation-aware drive where
    the law is (law[18]) and the rate limited, else ``_drive`` (r_c' = 0)."""
    if law[18] and rate_limit < math.inf:
        return _aware_drive(
            ref,
            ref_f,
            x[j],
            x[4 + j],
            x[8 + j],
            x[10 + j],
            x[12 + j],
            gains,
            rate_limit,
            torque_limit,
            law[7],
        )
    t, z_dot, r_dot, rate, dem = _drive(
        ref, x[j], x[4 + j], x[8 + j], x[10 + j], gains, rate_limit, torque_limit, law[7]
    )
    return t, z_dot, r_dot, 0.0, rate, dem


def _derivatives(x, references, terms, law, gains, limits):
    """(x', theta'', phi_c'', demands) of one lane under the laws' ``references``
    (``_references``: built once per stage time, and carried from the last stage to the next
    sample instant) with the plant's ``terms`` (M, b) at ``x`` (``_terms``: shared by the
    two evaluations at a sample instant). ``gains``: the slew's and the luff's (kp, ki, kd,
    back); ``limits``: (slew rate, slew torque, luff rate, luff torque)."""
    slew_ref, luff_ref, _, slew_f, luff_f = references
    ts, zs_dot, rs_dot, cs_dot, rate_s, dem_s = _axis(
        slew_ref, slew_f, x, 0, gains[0], limits[0], limits[1], law
    )
    tl, zl_dot, rl_dot, cl_dot, rate_l, dem_l = _axis(
        luff_ref, luff_f, x, 1, gains[1], limits[2], limits[3], law
    )
    qdd = accelerations_from_terms(terms, ts, tl)
    xd = (
        x[4],
        x[5],
        x[6],
        x[7],
        qdd[0],
        qdd[1],
        qdd[2],
        qdd[3],
        zs_dot,
        zl_dot,
        rs_dot,
        rl_dot,
        cs_dot,
        cl_dot,
    )
    return xd, qdd[2], qdd[3], (rate_s, dem_s, rate_l, dem_l)


def _frame(motion):
    """The ship's frame (``frames3d.ship_frame``) of its six motions."""
    surge, sway, heave, roll, pitch, yaw = motion
    return f3.ship_frame(roll, pitch, yaw, surge, sway, heave)


def _channel(c_re, c_im, omega, z_re, z_im, lane, law, k, j, error):
    """Channel j's (``_MOTION`` order: translations first) reading ``k`` and its error
    (``_reading``)."""
    m = dof(c_re, c_im, omega, z_re, z_im, lane, SENSED + _MOTION[j])
    if k < 0:
        return m, error
    noise, bias = (law[12], law[14]) if j < 3 else (law[11], law[13])
    e = reading_error(law[15], k, _MOTION[j], noise, law[17], error)
    return (m[0] + bias + e, m[1], m[2]), e


def _reading(c_re, c_im, omega, z_re, z_im, lane, law, k, errors):
    """Reading ``k`` of the lane's motion reference unit at the phasors z: the six measured
    rows (``stepping.SENSED``) with each channel's bias and error (``reading_error`` from the
    last reading's ``errors``, the Drake system's draws; ``k`` < 0: the stationary start's,
    without). Translations first (surge, sway, heave), then the angles. Returns (the six
    triples, errors), as tuples (no allocation in the stepping loop)."""
    args = (c_re, c_im, omega, z_re, z_im, lane, law, k)
    m0, e0 = _channel(*args, 0, errors[0])
    m1, e1 = _channel(*args, 1, errors[1])
    m2, e2 = _channel(*args, 2, errors[2])
    m3, e3 = _channel(*args, 3, errors[3])
    m4, e4 = _channel(*args, 4, errors[4])
    m5, e5 = _channel(*args, 5, errors[5])
    return (m0, m1, m2, m3, m4, m5), (e0, e1, e2, e3, e4, e5)


def _law_frame(true_frame, motion, law):
    """The ship's frame as the laws see it (``kinematics3d.law_ship`` of ``motion``, the true
    motion or the MRU's held reading, weighted by law[8]); the true frame itself where that
    is the same (no MRU, w = 1: the thesis's laws)."""
    if law[10] > 0.5 or law[8] != 1.0:
        return k3.law_ship(motion, law[8])
    return true_frame


def _motion(c_re, c_im, omega, z_re, z_im, lane):
    """The ship's (surge, sway, heave, roll, pitch, yaw) triples from the phasors."""
    return (
        dof(c_re, c_im, omega, z_re, z_im, lane, _MOTION[0]),
        dof(c_re, c_im, omega, z_re, z_im, lane, _MOTION[1]),
        dof(c_re, c_im, omega, z_re, z_im, lane, _MOTION[2]),
        dof(c_re, c_im, omega, z_re, z_im, lane, _MOTION[3]),
        dof(c_re, c_im, omega, z_re, z_im, lane, _MOTION[4]),
        dof(c_re, c_im, omega, z_re, z_im, lane, _MOTION[5]),
    )


def _wind(c_re, c_im, omega, z_re, z_im, lane, p):
    """The air's velocity at the cargo (the crane's frame) from the phasors' wind rows
    (``stepping.WIND_ROWS``); still air for a cargo without drag (it would move nothing)."""
    if p.k_r == 0.0 and p.k_t == 0.0 and p.k_v == 0.0:
        return (0.0, 0.0, 0.0)
    wx = dof(c_re, c_im, omega, z_re, z_im, lane, WIND_ROWS[0])[0]
    wz = dof(c_re, c_im, omega, z_re, z_im, lane, WIND_ROWS[1])[0]
    return (wx, 0.0, wz)


def _constants(numbers, laws, gains, limits, hoists, lane):
    """Lane ``lane``'s constants from the kernel's arrays (``prepare``): its crane's numbers,
    law (controlled, slew free, luff free, k, k_s, sigma_c, beta_c, K, w, cancels the
    translation, has an MRU, the MRU's angle and translation noise and bias, its seed, steps
    per reading and the error's memory), the drives' gains
    ((kp, ki, kd, back) of the slew and the luff), limits and hoist; the kernel's and the
    stationary start's (``_flow``)."""
    q = numbers[lane]
    p = Crane3dNumbers(
        q[0], q[1], q[2], q[3], q[4], q[5], q[6], q[7], q[8], q[9], q[10], q[11], q[12]
    )
    lw = laws[lane]
    law = (
        lw[0] > 0.5,
        lw[1] > 0.5,
        lw[2] > 0.5,
        lw[3],
        lw[4],
        lw[5],
        lw[6],
        lw[7],
        lw[8],
        lw[9] > 0.5,
        lw[10],
        lw[11],
        lw[12],
        lw[13],
        lw[14],
        lw[15],
        lw[16],
        lw[17],
        lw[18] > 0.5,
    )
    g = gains[lane]
    gn = ((g[0], g[1], g[2], g[3]), (g[4], g[5], g[6], g[7]))
    lim = (limits[lane, 0], limits[lane, 1], limits[lane, 2], limits[lane, 3])
    return p, law, gn, lim, (hoists[lane], 0.0, 0.0)


def _lane(
    lane,
    steps,
    k_from,
    h,
    decimate,
    numbers,
    laws,
    gains,
    limits,
    delays,
    hoists,
    c_re,
    c_im,
    omega,
    x_init,
    rings,
    out_stats,
    out_hist,
):
    """Step one lane (module docstring) and write its statistics and history."""
    p, law, gn, lim, hoist = _constants(numbers, laws, gains, limits, hoists, lane)
    n_in, n_out = delays[lane, 0], delays[lane, 1]
    ncomp = omega.shape[1]
    z_re, z_im, half_re, half_im = phasors(omega, lane, h)
    zs_re, zs_im = np.empty((3, ncomp)), np.empty((3, ncomp))
    ring_in, ring_out = ring_from(rings[lane, 0], n_in), ring_from(rings[lane, 1], n_out)
    x = np.empty(14)
    for j in range(14):
        x[j] = x_init[lane, j]
    x2 = np.empty(14)
    sums = np.zeros(8)  # theta, theta^2, phi, phi^2, luff rate, its square, slew rate, ...
    peak_t = peak_p = 0.0
    travel = np.zeros(4)  # luff lo, hi, slew lo, hi
    rate_l = rate_s = tq_l = tq_s = 0.0
    command_over = 0.0  # the drives' commanded rates over their limits, the largest
    sat = np.zeros(4)
    tq0_s = tq0_l = 0.0
    clearance = np.inf
    strike = np.nan
    last_side = 1.0
    count = 0
    tips = np.zeros(8)  # the tip's height, its rate, the cargo's x, z: sums and squares
    rate_count = 0
    last_height = 0.0
    bad = False
    m2 = _motion(c_re, c_im, omega, z_re, z_im, lane)
    w2 = _wind(c_re, c_im, omega, z_re, z_im, lane, p)
    f2 = _frame(m2)
    # The MRU's reading held at t_0 (before its first: the stationary value, without noise),
    # and the ship as the laws see it then.
    mru = law[10] > 0.5
    per_reading = int(law[16]) if mru else 1
    reading = m2
    errors = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    if mru:
        reading, errors = _reading(c_re, c_im, omega, z_re, z_im, lane, law, -1, errors)
    seen = _law_frame(f2, reading, law)
    level = k3.law_ship(m2, 0.0)  # the ship as a law of weight 0 sees it
    refs2 = _references(
        seen,
        ring_read(ring_in, held_slot(0, n_in)),
        ring_read(ring_out, held_slot(0, n_out)),
        hoist,
        p,
        law,
        level,
    )
    for k in range(steps + 1):
        advance(z_re, z_im, half_re, half_im, zs_re, zs_im)
        # The motion and the ship's frame at t (the last step's at t + h), t + h/2 and t + h.
        m0, f0, w0 = m2, f2, w2
        m1 = _motion(c_re, c_im, omega, zs_re[1], zs_im[1], lane)
        m2 = _motion(c_re, c_im, omega, zs_re[2], zs_im[2], lane)
        w1 = _wind(c_re, c_im, omega, zs_re[1], zs_im[1], lane, p)
        w2 = _wind(c_re, c_im, omega, zs_re[2], zs_im[2], lane, p)
        f1, f2 = _frame(m1), _frame(m2)
        s_in, s_out = held_slot(k, n_in), held_slot(k, n_out)
        t0 = _terms(x, f0, m0[5], hoist, p, w0)  # for the update's evaluation and k1 alike
        xd0, tdd, pdd, dem = _derivatives(x, refs2, t0, law, gn, lim)
        if law[0] and not (refs2[2] <= MISS_TOLERANCE * p.L):
            bad = True
        ring_write(ring_in, s_in, x[2], x[6], tdd)
        ring_write(ring_out, s_out, x[3], x[7], pdd)
        if k == 0:
            tq0_s, tq0_l = dem[1], dem[3]
        if k >= k_from:
            th, ph = x[2], x[3]
            peak_t, peak_p = max(peak_t, abs(th)), max(peak_p, abs(ph))
            sums[0] += th
            sums[1] += th * th
            sums[2] += ph
            sums[3] += ph * ph
            sums[4] += x[5]
            sums[5] += x[5] * x[5]
            sums[6] += x[4]
            sums[7] += x[4] * x[4]
            if count == 0:
                travel[0] = travel[1] = x[1]
                travel[2] = travel[3] = x[0]
            count += 1
            travel[0], travel[1] = min(travel[0], x[1]), max(travel[1], x[1])
            travel[2], travel[3] = min(travel[2], x[0]), max(travel[3], x[0])
            rate_l, rate_s = max(rate_l, abs(x[5])), max(rate_s, abs(x[4]))
            tq_s = max(tq_s, abs(dem[1] - tq0_s))
            tq_l = max(tq_l, abs(dem[3] - tq0_l))
            # what each PID is told to follow: r' + r_c' (``<axis>_command_rate``)
            if lim[0] < math.inf:
                command_over = max(command_over, abs(xd0[10] + xd0[12]) / lim[0])
            if lim[2] < math.inf:
                command_over = max(command_over, abs(xd0[11] + xd0[13]) / lim[2])
            sat[0] += h if abs(dem[2]) > lim[2] else 0.0
            sat[1] += h if abs(dem[3]) > lim[3] else 0.0
            sat[2] += h if abs(dem[0]) > lim[0] else 0.0
            sat[3] += h if abs(dem[1]) > lim[1] else 0.0
        if decimate > 0 and k % decimate == 0:
            i = k // decimate
            out_hist[0, lane, i], out_hist[1, lane, i] = x[2], x[3]
            out_hist[2, lane, i], out_hist[3, lane, i] = x[0], x[1]
        side, gap, tip, cargo = k3.boom_points_in(
            x[0], x[1], x[2], x[3], f0, m0[5], hoist[0], p.d, p.phi, p.L
        )
        clearance = min(clearance, gap)
        # the tip's vertical rate by the samples' difference (its samples at h apart)
        rate = (tip[1] - last_height) / h
        if k >= k_from:
            # no rate at the very first sample: it adds nothing and is not counted
            accumulate_tip(tips, tip[1], rate if k > 0 else 0.0, cargo[0], cargo[2])
            rate_count += 1 if k > 0 else 0
        last_height = tip[1]
        if side <= 0.0:
            strike = crossing_time((k - 1) * h, k * h, last_side, side) if k > 0 else 0.0
            break
        last_side = side
        if k == steps or bad:
            break
        d_in = ring_read(ring_in, delayed_slot(k, n_in))
        d_out = ring_read(ring_out, delayed_slot(k, n_out))
        # The MRU's reading at t_k, after the delay lines sampled with the last one (Drake's
        # discrete updates see the state before any of them), held over its period: the
        # laws' frame is the reading's over the step.
        if mru:
            if k % per_reading == 0:
                reading, errors = _reading(
                    c_re, c_im, omega, z_re, z_im, lane, law, k // per_reading, errors
                )
                seen = _law_frame(f0, reading, law)
            seen0 = seen1 = seen2 = seen
        else:
            seen0 = _law_frame(f0, m0, law)
            seen1 = _law_frame(f1, m1, law)
            seen2 = _law_frame(f2, m2, law)
        # Drake's RungeKutta3Integrator at a fixed step h (lanes.stepping).
        refs0 = _references(seen0, d_in, d_out, hoist, p, law, level)
        k1, _, _, _ = _derivatives(x, refs0, t0, law, gn, lim)
        rk3_stage2(x, k1, h, x2)
        refs1 = _references(seen1, d_in, d_out, hoist, p, law, level)
        k2, _, _, _ = _derivatives(x2, refs1, _terms(x2, f1, m1[5], hoist, p, w1), law, gn, lim)
        rk3_stage3(x, k1, k2, h, x2)
        refs2 = _references(seen2, d_in, d_out, hoist, p, law, level)  # next instant's too
        k3_, _, _, _ = _derivatives(x2, refs2, _terms(x2, f2, m2[5], hoist, p, w2), law, gn, lim)
        rk3_update(x, k1, k2, k3_, h)
        commit(z_re, z_im, zs_re, zs_im)
    n = max(count, 1)
    out = out_stats[lane]
    if bad:
        for j in range(out.shape[0]):
            out[j] = np.nan
        return
    out[0], out[3] = peak_t, peak_p
    out[1] = significant_from_sums(sums[0], sums[1], n)
    out[2] = math.sqrt(sums[1] / n)
    out[4] = significant_from_sums(sums[2], sums[3], n)
    out[5] = math.sqrt(sums[3] / n)
    out[6], out[7] = travel[1] - travel[0], rate_l
    out[8], out[9] = travel[3] - travel[2], rate_s
    out[10], out[11] = tq_l, tq_s
    out[12], out[13], out[14], out[15] = sat[0], sat[1], sat[2], sat[3]
    out[16], out[17] = clearance, strike
    tip_statistics(tips, max(count, 1), max(rate_count, 1), out[18:21])
    out[21] = significant_from_sums(sums[4], sums[5], n)
    out[22] = significant_from_sums(sums[6], sums[7], n)
    out[23] = command_over


def _all_lanes(
    steps,
    k_from,
    h,
    decimate,
    numbers,
    laws,
    gains,
    limits,
    delays,
    hoists,
    c_re,
    c_im,
    omega,
    x_init,
    rings,
    out_stats,
    out_hist,
):
    for lane in prange(numbers.shape[0]):
        _lane(
            lane,
            steps,
            k_from,
            h,
            decimate,
            numbers,
            laws,
            gains,
            limits,
            delays,
            hoists,
            c_re,
            c_im,
            omega,
            x_init,
            rings,
            out_stats,
            out_hist,
        )


def _flow(arrays):
    """The continuous flow x' = f(x, u, d) of the first lane of ``arrays`` (``prepare``'s),
    for its stationary start (``lanes.stationary``): u the ship's six motions' triples
    (surge, sway, heave, roll, pitch, yaw) and the same six measured (``FLOW_ROWS``), and in
    a wind the air's two rows (``FLOW_ROWS_WIND``), d the samples its two delay lines
    release; the
    kernel's own ``_frame``, ``_references``, ``_terms`` and ``_derivatives``."""
    names = ("numbers", "laws", "gains", "limits", "hoists")
    p, law, gains, limits, hoist = _constants(*(arrays[name] for name in names), 0)

    def flow(x, u, d):
        motion = tuple(tuple(u[3 * j : 3 * j + 3]) for j in range(6))
        ship = _frame(motion)
        # the laws' motion: the MRU's filters (unsampled) or the true
        measured = tuple(tuple(u[3 * j : 3 * j + 3]) for j in range(6, 12))
        seen = motion if law[10] < 0.5 else measured
        level = k3.law_ship(motion, 0.0)
        refs = _references(
            _law_frame(ship, seen, law), tuple(d[0]), tuple(d[1]), hoist, p, law, level
        )
        # the air at the cargo: u's wind rows when it carries them (``FLOW_ROWS_WIND``)
        wind = (u[36], 0.0, u[39]) if len(u) > 36 else (0.0, 0.0, 0.0)
        terms = _terms(x, ship, motion[5], hoist, p, wind)
        return np.array(_derivatives(x, refs, terms, law, gains, limits)[0])

    return flow


def _lines(arrays):
    """The 3-D lane's delay lines: the luff's on theta, the slew's on phi_c
    (``lanes.stationary``)."""
    n_in, n_out = (int(v) for v in arrays["delays"][0])
    return ((2, 6, n_in), (3, 7, n_out))


#: The motion rows (of ``stepping.sensed``) the flow's u carries: the six true, the six measured.
FLOW_ROWS = tuple(_MOTION) + tuple(SENSED + d for d in _MOTION)
#: The same and the air's velocity at the cargo (``stepping.WIND_ROWS``), for a lane in a wind.
FLOW_ROWS_WIND = FLOW_ROWS + WIND_ROWS

jitable(
    _drive,
    _aware_drive,
    _axis,
    _law_references,
    _constants,
    _terms,
    _wind,
    _references,
    _derivatives,
    _frame,
    _channel,
    _reading,
    _law_frame,
    _motion,
    _lane,
)
_compiled = compile_kernel(_all_lanes, fastmath=True)


def kernel(compiled: bool = True):
    """The 3-D lane loop, compiled when numba is there and ``compiled``, else interpreted."""
    return _compiled if (compiled and HAVE_NUMBA) else _all_lanes


def run_batch3d(
    lanes,
    horizon: float,
    sample_period: float | None = None,
    history_every: int = 0,
    compiled: bool = True,
    components: int = 0,
    statistics_from: float = 0.0,
) -> Batch3dResult:
    """Run every 3-D lane for ``horizon`` seconds (module docstring; the arguments as
    ``lanes.planar.run_batch``'s)."""
    arrays = prepare(lanes, components)
    h = sample_period_of(arrays, sample_period, history_every)
    steps, k_from = check_steps(h, horizon, statistics_from)
    stationary.apply(lanes, arrays, h, prepare, _flow, FLOW_ROWS, _lines, FLOW_ROWS_WIND)
    n = len(arrays["hoists"])
    stats = np.zeros((n, len(STATISTICS)))
    k = steps // history_every + 1 if history_every > 0 else 1
    hist = np.full((4, n, k), np.nan)
    run_kernel(
        kernel(compiled),
        steps,
        k_from,
        h,
        int(history_every),
        arrays["numbers"],
        arrays["laws"],
        arrays["gains"],
        arrays["limits"],
        arrays["delays"],
        arrays["hoists"],
        arrays["c_re"],
        arrays["c_im"],
        arrays["omega"],
        arrays["x_init"],
        arrays["rings"],
        stats,
        hist,
    )
    result = Batch3dResult.from_statistics(stats)
    if history_every > 0:
        result.t = np.arange(k) * history_every * h
        result.theta, result.phi, result.sigma, result.beta = hist
    return result


#: The 3-D crane's lane kind (``lanes.kinds``): what a study runs.
CRANE3D = LaneKind("crane3d", Lane3d, STATISTICS, run_batch3d, Batch3dResult.from_statistics)
Lane3d.KIND = CRANE3D
