"""The platform's drive chain: eq 4.18, the chosen PD's poles (Drake vs the polynomial), the
step response."""

import numpy as np
import pytest
from scipy import signal

from cranedrake import params
from cranedrake.figures.fig4_5_to_4_7 import damping_ratio, drake_closed_loop_poles, step_metrics
from cranedrake.systems import make_leg_pd, make_motors
from cranedrake.systems.leg_drive import closed_loop_polynomial, motor_matrices

DRIVE = params.PLATFORM_DRIVE
M = DRIVE.motor


def test_motor_is_eq_4_18():
    A, B, C, D = motor_matrices(M, 1)
    num, den = signal.ss2tf(A, B, C[:1], D[:1])
    # K_m / (R I s^2 + K_m K_b s), normalized by R I.
    ri = M.resistance * M.inertia
    np.testing.assert_allclose(
        den, [1, M.torque_constant * M.back_emf_constant / ri, 0], rtol=1e-12
    )
    np.testing.assert_allclose(num[0][-1], M.torque_constant / ri, rtol=1e-12)
    assert make_motors(M, 3).ToAutoDiffXd() is not None
    assert make_leg_pd(DRIVE).ToAutoDiffXd() is not None


def test_chosen_gains_place_poles_near_45_deg_and_drake_agrees():
    poles = np.roots(closed_loop_polynomial(DRIVE))
    zeta = damping_ratio(poles)
    assert zeta == pytest.approx(0.669, abs=0.005)  # thesis: "approximately +-45 deg"
    assert np.degrees(np.arccos(zeta)) == pytest.approx(45, abs=4)
    np.testing.assert_allclose(np.sort_complex(poles), drake_closed_loop_poles(DRIVE), rtol=1e-12)


def test_step_response_metrics_on_a_known_second_order_system():
    zeta, wn = 0.5, 10.0
    t = np.linspace(0, 3, 30001)
    _, y = signal.step(signal.TransferFunction([wn**2], [1, 2 * zeta * wn, wn**2]), T=t)
    m = step_metrics(t, y)
    assert m["overshoot_pct"] == pytest.approx(
        100 * np.exp(-np.pi * zeta / np.sqrt(1 - zeta**2)), rel=1e-3
    )
    assert m["settling_s"] == pytest.approx(0.81, abs=0.05)  # ~ 4 / (zeta wn) ... 2 % band


def test_bad_drive_parameters():
    with pytest.raises(ValueError, match="gear_ratio"):
        params.LegDrive(gear_ratio=0.0)
    with pytest.raises(ValueError, match="motor resistance"):
        params.DcMotor(0.0, 0.381, 0.381, 0.0, 1e-3)
