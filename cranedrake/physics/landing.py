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

* **The boom's luff, with the swing law** (``landing_luff``, issue 28's "swing controllers
  in the loop while lowering"): the tip's motion as the ship carries it, with the boom at its
  nominal luff beta_0, is the scene's; a luff beta moves the tip by L (cos, sin)(alpha + beta)
  less the same at beta_0 (eq 5.12's boom term, ``kinematics.tip_from_pivot``;
  ``luffed_tip``). The law is the thesis's, eqs 5.4 and 5.14 (``feedback_boom_reference``) on
  the rope's angle from the vertical (``rope_angle``) delayed by tau, with l the paid-out
  length; the drive a speed loop, beta' = clip(beta_r' + K (beta_r - beta), +-rate)
  (``luff_servo_rate``). While the load cell reads less than half the weight (the cargo on
  the deck, the rope slack: ``load_gate``, sampled with the law) the feedback waits and the
  boom only cancels the ship's motion. ASSUMPTION: the drive is stiff: the rope's pull on the
  boom does not slow it (the planar crane's coupled boom, ``BoomCargoPlant``, is the check of
  that in the thesis's runs).

``planar_derivatives`` is the whole model's right-hand side: the cargo's (x', y', x'', y'')
and the winch's (L', L''); ``planar_loads`` its forces (the rope's tension, the deck's
push). Scalar-generic (``min``, ``max``, ``abs``, ``np.tanh``, ``np.sqrt``): float,
AutoDiffXd, and the lanes' numba.
"""

from __future__ import annotations

import numpy as np

from cranedrake.physics.hoist import one_sided_force, rope_dissipation
from cranedrake.physics.kinematics import feedback_boom_reference, tip_from_pivot
from cranedrake.physics.wind import cargo_air_force

#: The pivot of ``luffed_tip``'s boom terms: the difference of two tips from one pivot.
_ORIGIN = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)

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


def planar_derivatives(state, tip, deck, command, p, wind=(0.0, 0.0)):
    """The reduced model's d/dt of ``state`` = (x, y, x', y', L, L') for the boom ``tip`` =
    (x, y, x', y'), the ``deck`` under the cargo = (y_D, y_D', x_D'), the winch's commanded
    rate ``command`` [m/s] (positive pays out: lowers), the numbers ``p``
    (``params.landing.LandingNumbers``) and the air's velocity at the cargo ``wind`` = (w_x,
    w_z) [m/s] along the crane frame's x (outboard) and z (the plane's normal): the air's drag
    is ``physics.wind.cargo_air_force``, the 3-D crane's, its in-plane part (ASSUMPTION: the
    out-of-plane push is left out; the wind across the plane still counts in the relative
    speed). Returns (x', y', x'', y'', L', L'')."""
    fx, fy, _, gx, gy, _ = planar_loads(state, tip, deck, p)
    air = cargo_air_force((wind[0], 0.0, wind[1]), (state[2], state[3], 0.0), 0.0, p.k_r,
                          p.k_t, p.k_v)  # fmt: skip
    rate = state[5]
    return (
        state[2],
        state[3],
        (fx + gx + air[0]) / p.mass,
        (fy + gy + air[1]) / p.mass - p.gravity,
        rate,
        winch_acceleration(rate, command, p.winch_speed, p.winch_acceleration, p.winch_gain),
    )


def rope_angle(x, y, vx, vy, tip_x, tip_y, tip_vx, tip_vy):
    """The rope's angle from the downward vertical, theta = atan2(x - x_P, y_P - y) (eq 5.1's
    cable angle, positive outboard), and its rate [rad, rad/s], from the cargo's and the
    tip's places and velocities."""
    dx, dy = x - tip_x, tip_y - y
    return np.arctan2(dx, dy), (dy * (vx - tip_vx) + dx * (vy - tip_vy)) / (dx * dx + dy * dy)


def luffed_tip(tip, roll, luff, luff_rate, swing):
    """The boom tip [x, y, x', y'] with the boom at ``luff`` [rad] turning at ``luff_rate``,
    from ``tip``, the tip as the ship carries it at the nominal luff, and the ship's ``roll``
    (alpha, alpha') in the crane's plane (module docstring); ``swing``:
    ``params.landing.SwingNumbers``."""
    r = (roll[0], roll[1], 0.0)
    at = tip_from_pivot(_ORIGIN, r, (luff, luff_rate, 0.0), swing.boom_length)
    at0 = tip_from_pivot(_ORIGIN, r, (swing.luff, 0.0, 0.0), swing.boom_length)
    return (
        tip[0] + (at[0] - at0[0]),
        tip[1] + (at[1] - at0[1]),
        tip[2] + (at[2] - at0[2]),
        tip[3] + (at[3] - at0[3]),
    )


#: ASSUMPTION: the load cell's share of the weight above which the swing law acts (below it the
#: cargo rests on the deck, the rope slack: its angle is not a pendulum's).
LOAD_GATE = 0.5


def load_gate(tension, gate_tension):
    """1 where the rope's ``tension`` [N] (the load cell) is above ``gate_tension`` [N]
    (``LOAD_GATE`` of the weight: the cargo hangs), else 0 (it rests on the deck): the swing
    law's feedback then waits, and the boom only cancels the ship's motion."""
    return 1.0 if tension > gate_tension else 0.0


def luff_reference(delayed, roll, sway, paid_out, swing, gate=1.0):
    """The swing law's luff reference (beta_r, beta_r') [rad, rad/s]: eqs 5.4 and 5.14
    (``kinematics.feedback_boom_reference``) on the ``delayed`` rope angle (theta, theta') at
    t - tau, with k l = k L for the ``paid_out`` length L (its rate left out of the reference's
    rate: L' / L is at most 0.02 1/s), the ship's measured ``roll`` and ``sway`` (value, rate)
    in the crane's plane at its centre of gravity; ``swing``: ``SwingNumbers``; ``gate``: the
    feedback's weight (``load_gate``: 0 while the cargo rests on the deck). Out of the boom's
    reach it is NaN (``kinematics.luff_for_tip_x``): the LeafSystem refuses it first."""
    ref = feedback_boom_reference(
        (delayed[0], delayed[1], 0.0), (roll[0], roll[1], 0.0), swing.x0,
        swing.gain * gate * paid_out, swing.d, swing.phi, swing.boom_length,
        (sway[0], sway[1], 0.0), swing.weight, swing.cancel_translation > 0.5,
    )  # fmt: skip
    return ref[0], ref[1]


def luff_servo_rate(luff, reference, reference_rate, swing):
    """The luff drive's rate beta' = clip(beta_r' + K (beta_r - beta), +-rate) (module
    docstring); zero where the law is off (``swing.on``: the boom held at its luff)."""
    if swing.on < 0.5:
        return 0.0 * luff
    rate = reference_rate + swing.servo_gain * (reference - luff)
    return min(max(rate, -swing.luff_rate), swing.luff_rate)
