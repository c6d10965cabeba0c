"""Rotation kinematics (eqs 3.1, 3.2, 3.7, 3.8) and the EulerRateIntegrator LeafSystem."""

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, Linearize
from scipy.integrate import solve_ivp

from cranedrake.physics.rotation import body_rates, euler_rates, rotation_matrix
from cranedrake.systems import EulerRateIntegrator, PitchSingularity


def test_rotation_matrix_is_the_product_of_eq_3_1():
    phi, theta, psi = 0.3, -0.2, 1.1
    c, s = np.cos, np.sin
    r1 = np.array([[1, 0, 0], [0, c(phi), s(phi)], [0, -s(phi), c(phi)]])
    r2 = np.array([[c(theta), 0, -s(theta)], [0, 1, 0], [s(theta), 0, c(theta)]])
    r3 = np.array([[c(psi), s(psi), 0], [-s(psi), c(psi), 0], [0, 0, 1]])
    R = rotation_matrix(phi, theta, psi)
    np.testing.assert_allclose(R, r1 @ r2 @ r3, atol=1e-15)
    np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-15)


def test_eq_3_8_inverts_eq_3_7():
    rng = np.random.default_rng(1)
    for _ in range(20):
        angles = rng.uniform(-1, 1, 3)
        rates = rng.uniform(-2, 2, 3)
        np.testing.assert_allclose(
            body_rates(*angles, *euler_rates(*angles, *rates)), rates, rtol=1e-12, atol=1e-12
        )


def test_euler_rates_match_the_angular_velocity_of_the_rotation():
    """R' = -[w]x R for d = R b with w the body rates (p, q, r) in D: a finite-difference check
    that eq 3.8 is the kinematics of eq 3.2."""
    angles, rates = np.array([0.2, 0.3, -0.4]), np.array([0.5, -0.7, 0.9])
    dt = 1e-6
    ad = np.array(euler_rates(*angles, *rates))
    dR = (rotation_matrix(*(angles + dt * ad)) - rotation_matrix(*(angles - dt * ad))) / (2 * dt)
    p, q, r = rates
    wx = np.array([[0, -r, q], [r, 0, -p], [-q, p, 0]])
    np.testing.assert_allclose(dR, -wx @ rotation_matrix(*angles), atol=1e-8)


def _integrate(rates, horizon, x0=(0.0, 0.0, 0.0)):
    builder = DiagramBuilder()
    integrator = builder.AddSystem(EulerRateIntegrator())
    src = builder.AddSystem(ConstantVectorSource(np.asarray(rates, float)))
    builder.Connect(src.get_output_port(), integrator.body_rates_input)
    diagram = builder.Build()
    sim = Simulator(diagram)
    sim.get_mutable_integrator().set_target_accuracy(1e-10)
    ctx = integrator.GetMyMutableContextFromRoot(sim.get_mutable_context())
    ctx.SetContinuousState(np.asarray(x0, float))
    sim.AdvanceTo(horizon)
    return integrator, ctx


def test_integrator_matches_solve_ivp_and_outputs_the_rotation():
    rates = [0.2, -0.1, 0.05]
    integrator, ctx = _integrate(rates, 3.0)
    ref = solve_ivp(
        lambda t, x: euler_rates(*x, *rates), (0, 3.0), [0, 0, 0], rtol=1e-12, atol=1e-14
    ).y[:, -1]
    np.testing.assert_allclose(integrator.euler_angles_output.Eval(ctx), ref, atol=1e-8)
    np.testing.assert_allclose(
        integrator.rotation_output.Eval(ctx).reshape(3, 3), rotation_matrix(*ref), atol=1e-8
    )


def test_pure_roll_rate_integrates_to_roll():
    integrator, ctx = _integrate([0.3, 0.0, 0.0], 2.0)
    np.testing.assert_allclose(integrator.euler_angles_output.Eval(ctx), [0.6, 0, 0], atol=1e-9)


def test_pitch_near_90_deg_raises_a_clear_error():
    with pytest.raises(PitchSingularity, match="pitch .* exceeds pitch_limit"):
        _integrate([0.0, 1.0, 0.0], 2.0)  # pitch reaches 85 deg at 1.48 s
    with pytest.raises(ValueError, match="pitch_limit"):
        EulerRateIntegrator(pitch_limit=2.0)


def test_autodiff_linearization():
    integrator = EulerRateIntegrator()
    assert integrator.ToAutoDiffXd() is not None
    ctx = integrator.CreateDefaultContext()
    integrator.body_rates_input.FixValue(ctx, np.zeros(3))
    lin = Linearize(integrator, ctx, output_port_index=integrator.euler_angles_output.get_index())
    np.testing.assert_allclose(lin.A(), np.zeros((3, 3)), atol=1e-15)
    # At level attitude the Euler rates are the body rates (eq 3.8 at zero angles).
    np.testing.assert_allclose(lin.B(), np.eye(3), atol=1e-15)
