"""The perturbation solutions of section 3.3 against the integrated eq 3.8, with errors that
scale as the neglected order."""

import numpy as np
import pytest

from cranedrake.figures.fig3_2 import integrate_body_rates
from cranedrake.physics.euler_perturbation import (
    PRINTED_EQ_3_31_SIN3_COEFFICIENTS,
    euler_angles_perturbation,
)

A1, A2 = np.radians(5.0), np.radians(2.5)


def _errors(f1, f2, scale, horizon=6.0):
    a1, a2 = scale * A1, scale * A2
    t, numeric = integrate_body_rates(a1, f1, a2, f2, horizon)
    analytic = np.array(euler_angles_perturbation(t, a1, 2 * np.pi * f1, a2, 2 * np.pi * f2))
    return np.max(np.abs(numeric - analytic), axis=1)


@pytest.mark.parametrize(
    "f1, f2",
    [(0.25, 0.5), (0.5, 0.5), (1.0, 0.5), (0.37, 0.5)],
    ids=["eq3.29_half", "eq3.31_equal", "eq3.33_double", "eq3.35_general"],
)
def test_error_is_of_the_neglected_order(f1, f2):
    """Neglected: eps^5 in phi and theta, eps^4 in psi. Halving both amplitudes must shrink the
    errors by 2^5 and 2^4 (within 25 %: the next order's share), and the errors at the
    thesis's amplitudes must sit well below the first neglected term's size."""
    full, half = _errors(f1, f2, 1.0), _errors(f1, f2, 0.5)
    ratios = full / half
    assert ratios[0] == pytest.approx(32.0, rel=0.25)  # phi
    assert ratios[1] == pytest.approx(32.0, rel=0.25)  # theta
    assert ratios[2] == pytest.approx(16.0, rel=0.25)  # psi
    eps = max(A1, A2)
    horizon_cycles = 6.0 * 2 * np.pi * max(f1, f2)  # secular terms grow with W t
    # The first neglected terms, eps^5 (phi, theta) and eps^4 (psi), grown at most linearly
    # by the secular terms over the horizon.
    assert np.all(full[:2] < eps**5 * horizon_cycles)
    assert full[2] < eps**4 * horizon_cycles


def test_printed_eq_3_31_coefficients_are_wrong():
    """With the printed sin(3 W t) coefficients (1/3, -1/3) the error is ~A1^2 A2 / 3, three
    orders above the corrected solution's."""
    f = 0.5
    w = 2 * np.pi * f
    t, numeric = integrate_body_rates(A1, f, A2, f, 6.0)
    phi, theta, _ = euler_angles_perturbation(t, A1, w, A2, w)
    printed_theta = theta + (
        PRINTED_EQ_3_31_SIN3_COEFFICIENTS["theta"] - 1 / 24
    ) * A1**2 * A2 * np.sin(3 * w * t)
    printed_phi = phi + (PRINTED_EQ_3_31_SIN3_COEFFICIENTS["phi"] + 1 / 12) * A1 * A2**2 * np.sin(
        3 * w * t
    )
    assert np.max(np.abs(printed_theta - numeric[1])) > 1e3 * np.max(np.abs(theta - numeric[1]))
    assert np.max(np.abs(printed_phi - numeric[0])) > 1e2 * np.max(np.abs(phi - numeric[0]))


def test_bad_frequency_refused():
    with pytest.raises(ValueError, match="frequencies"):
        euler_angles_perturbation(np.zeros(3), A1, 0.0, A2, 1.0)
