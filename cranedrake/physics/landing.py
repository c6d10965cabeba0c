"""The reduced landing model (issue 28): the cargo as a point mass on the elastic hoist rope,
the lighter's deck under it, and the winch that pays the rope out, in the crane's plane
(x outboard, y up, as ``kinematics``). The MultibodyPlant scene (``builders.landing_scene``)
is its full counterpart; both call ``physics.hoist.one_sided_force``.

* **The rope** (``rope_force``): from the boom tip P to the cargo's hook point G, the chord
  r = G - P, its length s = |r|; the stretch of the paid-out length L is e = s - L, its rate
  e' = r . r' / s - L'; the tension T = f(e, e'; EA / L, d) (Hunt and Crossley, tension only)
  pulls the cargo toward the tip: F = -T r / s. Its dissipation d keeps the rope's damping
  ratio at every paid-out length (``hoist.rope_dissipation``).
* **The deck** (``deck_force``): the cargo's bottom at height y - h / 2 (its centre at G,
  ASSUMPTION: the hook at the centre, the container level) meets the deck at height y_D
  with the penetration p = y_D - (y - h / 2), p' = y_D' - y'; the push N = n f(p, p'; k_c,
  d_c) of its ``n`` corners landing together (flat; the MultibodyPlant scene lets them land
  one by one); friction against the deck's horizontal velocity, regularised Coulomb,
  F_t = -mu N tanh((x' - x_D') / v_s) (``SLIP_SPEED``; sticking becomes a stiff creep).
* **The winch** (``winch_acceleration``): the paid-out rate L' follows the commanded rate,
  clipped to the winch's speed, at a first-order gain, its acceleration clipped to the
  winch's: L'' = clip(K (clip(u, +-V) - L'), +-A).

``planar_derivatives`` is the whole model's right-hand side: the cargo's (x', y', x'', y'')
and the winch's (L', L''); ``planar_loads`` its forces (the rope's tension, the deck's
push). Scalar-generic (``min``, ``max``, ``abs``, ``np.tanh``, ``np.sqrt``): float,
AutoDiffXd, and the lanes' numba.
"""

from __future__ import annotations

import numpy as np

from cranedrake.physics.hoist import one_sided_force, rope_dissipation

#: ASSUMPTION: the slip speed of the regularised friction [m/s]: below it, friction is
#: viscous (a sticking cargo creeps at a few mm/s).
SLIP_SPEED = 0.01


def rope_force(x, y, vx, vy, tip_x, tip_y, tip_vx, tip_vy, paid_out, paid_out_rate, ea, d):
    """(F_x, F_y) [N] of the rope on the cargo (module docstring) and its tension T [N]."""
    rx, ry = x - tip_x, y - tip_y
    s = np.sqrt(rx * rx + ry * ry)
    stretch = s - paid_out
    rate = (rx * (vx - tip_vx) + ry * (vy - tip_vy)) / s - paid_out_rate
    tension = one_sided_force(stretch, rate, ea / paid_out, d)
    return -tension * rx / s, -tension * ry / s, tension


def bottom_gap(y, height, deck_y):
    """The cargo's bottom above the deck [m]: y - h / 2 - y_D (its centre at height y; the
    penetration is its negative)."""
    return y - 0.5 * height - deck_y


def deck_force(y, vx, vy, height, deck_y, deck_vy, deck_vx, corners, k, d, friction):
    """(F_x, F_y) [N] of the deck on the cargo (module docstring) and its push N [N]."""
    push = corners * one_sided_force(-bottom_gap(y, height, deck_y), deck_vy - vy, k, d)
    return -friction * push * np.tanh((vx - deck_vx) / SLIP_SPEED), push, push


def winch_acceleration(rate, command, max_speed, max_acceleration, gain):
    """L'' = clip(K (clip(u, +-V) - L'), +-A) [m/s^2] (module docstring)."""
    target = min(max(command, -max_speed), max_speed)
    return min(max(gain * (target - rate), -max_acceleration), max_acceleration)


def planar_loads(state, tip, deck, p):
    """The rope's and the deck's forces on the cargo in the ``state`` of
    ``planar_derivatives``: (F_x, F_y, T) of the rope and (F_x, F_y, N) of the deck [N]."""
    x, y, vx, vy, length, rate = state
    d = rope_dissipation(p.ea, p.mass, length, p.rope_damping_ratio, p.gravity)
    rope = rope_force(x, y, vx, vy, *tip, length, rate, p.ea, d)
    on_deck = deck_force(
        y, vx, vy, p.height, *deck, p.corners, p.corner_stiffness, p.corner_dissipation,
        p.friction,
    )  # fmt: skip
    return (*rope, *on_deck)


def planar_derivatives(state, tip, deck, command, p):
    """The reduced model's d/dt of ``state`` = (x, y, x', y', L, L') for the boom ``tip`` =
    (x, y, x', y'), the ``deck`` under the cargo = (y_D, y_D', x_D'), the winch's commanded
    rate ``command`` [m/s] (positive pays out: lowers) and the numbers ``p``
    (``params.landing.LandingNumbers``). Returns (x', y', x'', y'', L', L'')."""
    fx, fy, _, gx, gy, _ = planar_loads(state, tip, deck, p)
    rate = state[5]
    return (
        state[2],
        state[3],
        (fx + gx) / p.mass,
        (fy + gy) / p.mass - p.gravity,
        rate,
        winch_acceleration(rate, command, p.winch_speed, p.winch_acceleration, p.winch_gain),
    )
