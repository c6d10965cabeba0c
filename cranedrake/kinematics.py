"""Planar crane kinematics on the rolling, heaving ship (thesis Fig 5.4, eqs 5.12-5.14).

Plain functions of scalars, written with ``np.sin``/``np.cos``/``np.sqrt`` so that they run
on floats and on Drake's AutoDiffXd alike (DESIGN.md section 4). Every LeafSystem that needs
the boom pivot, the boom tip, or the luff angle for a tip target calls these: one place
for each equation.

Conventions: inertial x horizontal (outboard), y up, origin on the vertical through the
ship's CG; ``alpha`` is roll (counter-clockwise, lifting the boom side), ``h`` heave;
``beta`` the boom angle relative to the deck. Motions are passed as (value, rate,
acceleration) triples.
"""

from __future__ import annotations

import numpy as np
from pydrake.common.containers import namedview

from ._scalar import value_of as _value

STILL = (0.0, 0.0, 0.0)

#: Named views (pydrake ``namedview``) of the signals the systems pass around: a motion's
#: [value, rate, acceleration] and the boom tip's [x, y, x', y', x'', y''].
Motion = namedview("Motion", ("value", "rate", "acceleration"))
TipView = namedview("TipView", ("x", "y", "vx", "vy", "ax", "ay"))


def pivot_motion(roll, heave, d, phi, sway=STILL):
    """Position, velocity and acceleration of the boom pivot O.

    r_O = (s + d cos(phi + alpha), h + d sin(phi + alpha)): the first term of eq 5.12, with
    the heave h added vertically and the sway s (the ship's in-plane horizontal motion, zero
    in the thesis) horizontally.

    Returns (x, y, vx, vy, ax, ay).
    """
    a, ad, add = roll
    h, hd, hdd = heave
    sw, swd, swdd = sway
    c, s = np.cos(phi + a), np.sin(phi + a)
    return (sw + d * c, h + d * s,
            swd - d * s * ad, hd + d * c * ad,
            swdd - d * c * ad * ad - d * s * add, hdd - d * s * ad * ad + d * c * add)


def tip_motion(roll, heave, boom, d, phi, L, sway=STILL):
    """Position, velocity and acceleration of the boom tip P (eq 5.12, with heave).

    r_P = r_O + L (cos gamma, sin gamma), gamma = alpha + beta.

    ``boom`` is (beta, beta_dot, beta_ddot); ``sway`` as in ``pivot_motion``.
    Returns (x, y, vx, vy, ax, ay).
    """
    ox, oy, ovx, ovy, oax, oay = pivot_motion(roll, heave, d, phi, sway)
    g = roll[0] + boom[0]
    gd = roll[1] + boom[1]
    gdd = roll[2] + boom[2]
    c, s = np.cos(g), np.sin(g)
    return (ox + L * c, oy + L * s,
            ovx - L * s * gd, ovy + L * c * gd,
            oax - L * s * gdd - L * c * gd * gd, oay + L * c * gdd - L * s * gd * gd)


def boom_clearance(cargo_x, cargo_y, pivot_x, pivot_y, tip_x, tip_y):
    """Distance [m] from the cargo's centre to the boom's centre line, the segment from the
    pivot O to the tip P: |r_G - (r_O + s (r_P - r_O))| with s = clip(((r_G - r_O) . (r_P -
    r_O)) / |r_P - r_O|^2, 0, 1). Runs on floats and on numpy arrays (a whole run at once)."""
    sx, sy = tip_x - pivot_x, tip_y - pivot_y
    s = np.clip(((cargo_x - pivot_x) * sx + (cargo_y - pivot_y) * sy) / (sx * sx + sy * sy),
                0.0, 1.0)
    return np.hypot(cargo_x - (pivot_x + s * sx), cargo_y - (pivot_y + s * sy))


class UnreachableTipTarget(RuntimeError):
    """The delayed-feedback law asked for a tip position the boom cannot reach."""


def luff_for_tip_x(tip_x, roll, d, phi, L):
    """Boom angle relative to the deck that puts the tip at inertial x, with its derivatives.

    Eq 5.13: beta = acos((x_p - d cos(phi + alpha)) / L) - alpha, the upper (boom above the
    pivot) branch. ``tip_x`` and ``roll`` are (value, rate, acceleration) triples; the
    derivatives follow by the chain rule, with u = (x_p - d cos(phi + alpha)) / L and
    s = sqrt(1 - u^2):

        beta_dot  = -u_dot / s - alpha_dot
        beta_ddot = -u_ddot / s - u u_dot^2 / s^3 - alpha_ddot

    Raises ``UnreachableTipTarget`` (naming the target and the reach) when |u| >= 1.
    Returns (beta, beta_dot, beta_ddot).
    """
    x, xd, xdd = tip_x
    a, ad, add = roll
    c, s_ = np.cos(phi + a), np.sin(phi + a)
    u = (x - d * c) / L
    if not (-1.0 < u < 1.0):
        lo = d * c - L
        hi = d * c + L
        raise UnreachableTipTarget(
            f"tip target x_p = {_value(x):.6g} m is beyond the boom's reach: at roll "
            f"{_value(a):.4g} rad the tip can reach x in ({_value(lo):.6g}, {_value(hi):.6g}) m "
            f"(boom length L = {_value(L):.6g} m). Reduce the gain k or the hoist length l, "
            "or move x_0.")
    ud = (xd + d * s_ * ad) / L
    udd = (xdd + d * c * ad * ad + d * s_ * add) / L
    s = np.sqrt(1.0 - u * u)
    beta = np.arccos(u) - a
    beta_d = -ud / s - ad
    beta_dd = -udd / s - u * ud * ud / (s * s * s) - add
    return beta, beta_d, beta_dd
