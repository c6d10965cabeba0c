"""Perturbation solutions of the Euler-angle kinematics for sinusoidal roll and pitch rates
(thesis section 3.3, eqs 3.9-3.35).

Body rates p = A1 W1 cos(W1 t), q = A2 W2 cos(W2 t), r = 0, frames aligned at t = 0. A
straightforward expansion of eq 3.8 to third order in the amplitudes gives four cases of the
frequency ratio. Neglected: O(eps^4) in psi, O(eps^5) in theta and phi (eps ~ A1, A2); the
resonant cases carry secular terms that grow with t.

Corrections to the printed solution. Eq 3.31 (W1 = W2) prints the sin(3 W t) coefficients as
+1/3 A1^2 A2 (theta) and -1/3 A1 A2^2 (phi). Integrating eq 3.25 with C2 = C3 = 0 (as eq 3.30
itself does) gives +1/24 and -1/12:

    theta_3' = -1/4 A1^2 A2 W cos(W t) + 1/8 A1^2 A2 W [cos(W t) + cos(3 W t)]
             -> theta_3 = -1/8 A1^2 A2 sin(W t) + 1/24 A1^2 A2 sin(3 W t),
    phi_3'   =  1/4 A1 A2^2 W [cos(W t) - cos(3 W t)]
             -> phi_3   =  1/4 A1 A2^2 sin(W t) - 1/12 A1 A2^2 sin(3 W t).

``tests/test_euler_perturbation.py`` confirms the corrected coefficients against the
integrated eq 3.8 (the printed ones are off by ~A1^2 A2 / 3). The other three cases
(eqs 3.29, 3.33, 3.35) check out as printed.
"""

from __future__ import annotations

import numpy as np


def _case(w1: float, w2: float, rtol: float = 1e-12) -> str:
    if abs(w1 - 0.5 * w2) <= rtol * w2:
        return "half"
    if abs(w1 - w2) <= rtol * w2:
        return "equal"
    if abs(w1 - 2.0 * w2) <= rtol * w2:
        return "double"
    return "general"


def euler_angles_perturbation(t, a1: float, w1: float, a2: float, w2: float):
    """(phi, theta, psi)(t) to third order for p = a1 w1 cos(w1 t), q = a2 w2 cos(w2 t), r = 0.

    ``w1``, ``w2`` in rad/s, ``a1``, ``a2`` in rad. Chooses eq 3.29 (w1 = w2 / 2), eq 3.31
    (w1 = w2, corrected, see the module docstring), eq 3.33 (w1 = 2 w2) or eq 3.35.
    """
    if not (w1 > 0 and w2 > 0):
        raise ValueError(f"frequencies w1, w2 must be > 0 rad/s; got {w1!r}, {w2!r}")
    t = np.asarray(t, dtype=float)
    A1, A2 = a1, a2
    case = _case(w1, w2)
    s, c = np.sin, np.cos
    if case == "half":  # eq 3.29
        W = w2
        psi = -2 / 3 * A1 * A2 + A1 * A2 * c(W / 2 * t) - 1 / 3 * A1 * A2 * c(3 * W / 2 * t)
        theta = (
            A2 * s(W * t)
            + 1 / 8 * A1**2 * A2 * W * t
            - 1 / 4 * A1**2 * A2 * s(W * t)
            + 1 / 16 * A1**2 * A2 * s(2 * W * t)
        )
        phi = (
            A1 * s(W / 2 * t)
            + 1 / 6 * A1 * A2**2 * s(3 * W / 2 * t)
            - 1 / 10 * A1 * A2**2 * s(5 * W / 2 * t)
        )
    elif case == "equal":  # eq 3.31, corrected sin(3 W t) coefficients
        W = w2
        psi = 1 / 4 * A1 * A2 - 1 / 4 * A1 * A2 * c(2 * W * t)
        theta = A2 * s(W * t) - 1 / 8 * A1**2 * A2 * s(W * t) + 1 / 24 * A1**2 * A2 * s(3 * W * t)
        phi = A1 * s(W * t) + 1 / 4 * A1 * A2**2 * s(W * t) - 1 / 12 * A1 * A2**2 * s(3 * W * t)
    elif case == "double":  # eq 3.33
        W = w2
        psi = 2 / 3 * A1 * A2 - 1 / 2 * A1 * A2 * c(W * t) - 1 / 6 * A1 * A2 * c(3 * W * t)
        theta = (
            A2 * s(W * t)
            - 1 / 4 * A1**2 * A2 * s(W * t)
            + 1 / 24 * A1**2 * A2 * s(3 * W * t)
            + 1 / 40 * A1**2 * A2 * s(5 * W * t)
        )
        phi = A1 * s(2 * W * t) + 1 / 4 * A1 * A2**2 * W * t - 1 / 16 * A1 * A2**2 * s(4 * W * t)
    else:  # eq 3.35
        dm, dp = w1 - w2, w1 + w2
        psi = (
            A1 * A2 * w1 * w2 / (dm * dp)
            - A1 * A2 * w2 / (2 * dm) * c(dm * t)
            - A1 * A2 * w2 / (2 * dp) * c(dp * t)
        )
        theta = (
            A2 * s(w2 * t)
            - 1 / 4 * A1**2 * A2 * s(w2 * t)
            + A1**2 * A2 * w2 / (8 * (2 * w1 - w2)) * s((2 * w1 - w2) * t)
            + A1**2 * A2 * w2 / (8 * (2 * w1 + w2)) * s((2 * w1 + w2) * t)
        )
        phi = (
            A1 * s(w1 * t)
            + A1 * A2**2 * w2 / (4 * (w1 - 2 * w2)) * s((w1 - 2 * w2) * t)
            - A1 * A2**2 * w2 / (4 * (w1 + 2 * w2)) * s((w1 + 2 * w2) * t)
        )
    return phi, theta, psi


#: The coefficients of eq 3.31 as printed (for the test that shows they are wrong).
PRINTED_EQ_3_31_SIN3_COEFFICIENTS = {"theta": 1 / 3, "phi": -1 / 3}
