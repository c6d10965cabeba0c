"""The frequency-domain companion: the linear cable swing of the planar crane driven by the
ship's motion, for screening sea states before the nonlinear runs.

Linearized, eq 5.3 with the boom tip's horizontal motion x_p(t) is

    theta'' + 2 mu theta' + w0^2 theta = -(x_p'' + 2 mu x_p') / l.

* Uncontrolled (boom fixed at beta_0): the tip moves with the ship, x_p = s - H alpha to first
  order, with s the sway, alpha the roll and H = d sin(phi) + L sin(beta_0) the tip's height
  above the centre of gravity (eq 5.12 linearized). So Theta = -(s^2 + 2 mu s) X_p /
  (l (s^2 + 2 mu s + w0^2)).
* Controlled (eq 5.4 through eq 5.14, boom ideal): the law holds the tip at x_0 + k l
  sin(theta(t - tau)) in inertial x relative to the pivot's line, so the roll cancels and only
  the sway reaches the tip: x_p = s + k l theta(t - tau), and Theta = -(s^2 + 2 mu s) S /
  (l Delta(s)) with Delta(s) = (s^2 + 2 mu s)(1 + k e^{-s tau}) + w0^2, the characteristic
  function of eq 5.6. The sampled delay line lags by tau + h/2 on average, which is used.

Heave enters only parametrically (second order) and is left out. For a motion given as a sum
of sinusoids (``MotionComponents``) each component passes through H(i w_e) (signed
frequencies are fine: H(-i w) is the conjugate of H(i w)), and the swing's variance is the sum
of |theta_i|^2 / 2: the significant amplitude is twice its square root.
"""

from __future__ import annotations

import numpy as np

from ..params import Crane, DelayedFeedback
from .rao import DOFS, at_point
from .ship_motion import MotionComponents, to_crane_plane
from .spectra import spreading
from .waves import encounter_frequency


def swing_transfer(omega, crane: Crane, feedback: DelayedFeedback | None = None):
    """(H_sway, H_roll): the cable angle per unit sway [rad/m] and per unit roll [rad/rad] at
    the frequencies ``omega`` (module docstring)."""
    b, c = crane.boom, crane.cargo
    s = 1j * np.asarray(omega, dtype=float)
    w0, mu, l = c.natural_frequency, c.damping, c.cable_length
    p = s * s + 2 * mu * s
    if feedback is None:
        h_sway = -p / (l * (p + w0 * w0))
        return h_sway, -b.nominal_tip_height * h_sway
    tau = feedback.delay + feedback.sample_period / 2
    delta = p * (1 + feedback.gain * np.exp(-s * tau)) + w0 * w0
    return -p / (l * delta), np.zeros_like(s)


def linear_swing(motion: MotionComponents, crane: Crane,
                 feedback: DelayedFeedback | None = None) -> np.ndarray:
    """The complex swing amplitude of each component (its theta is Re{a e^{i w_e t}})."""
    h_sway, h_roll = swing_transfer(motion.omega, crane, feedback)
    return h_sway * motion.c[DOFS.index("sway")] + h_roll * motion.c[DOFS.index("roll")]


def significant_swing(motion: MotionComponents, crane: Crane,
                      feedback: DelayedFeedback | None = None) -> float:
    """The linear estimate of the significant swing (2 sigma) [rad]."""
    theta = linear_swing(motion, crane, feedback)
    return float(2.0 * np.sqrt(0.5 * np.sum(np.abs(theta) ** 2)))


def significant_swing_spectral(sea, table, crane_position, crane: Crane,
                               feedback: DelayedFeedback | None = None, speed: float = 0.0,
                               points: int = 40_000, directions: int = 181) -> float:
    """The linear significant swing from the spectrum itself, 2 sqrt(int int |H_sway R_sway +
    H_roll R_roll|^2 S(w) D(b) dw db), with the RAOs R at the crane's station in the crane's
    plane and H at the encounter frequency. The frequency grid (``points``) resolves the
    pendulum's resonance however lightly damped, which a realisation's components cannot: a
    realisation's estimate scatters about this one from seed to seed."""
    lo, hi = sea.frequency_band()
    w = np.linspace(lo, hi, points)
    if sea.spreading is None:
        heads, weights = np.array([sea.heading]), np.array([1.0])
    else:
        rel = np.linspace(-np.pi, np.pi, directions)
        weights = spreading(rel, sea.spreading) * (rel[1] - rel[0])
        heads = sea.heading + rel
    total = 0.0
    station = (crane_position[0], 0.0, 0.0)
    for head, weight in zip(heads, weights):
        rao = to_crane_plane(at_point(table.at(w, np.full_like(w, head)), station))
        sway, roll = rao[DOFS.index("sway")], rao[DOFS.index("roll")]
        h_sway, h_roll = swing_transfer(encounter_frequency(w, head, speed), crane, feedback)
        total += weight * np.trapezoid(np.abs(h_sway * sway + h_roll * roll) ** 2
                                       * sea.density(w), w)
    return float(2.0 * np.sqrt(total))
