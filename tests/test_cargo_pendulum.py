"""CargoPendulum (eq 5.3): energy, period, drag, forcing terms, AutoDiff."""

import numpy as np
import pytest
from conftest import simulate_pendulum_on_fixed_tip
from pydrake.systems.primitives import Linearize

from cranedrake import params
from cranedrake.metrics import log_decrement
from cranedrake.systems import CargoPendulum, cargo_angular_acceleration


def _lmg(cargo):
    return cargo.cable_length, cargo.damping, cargo.gravity


def test_small_amplitude_period_is_2pi_sqrt_l_over_g():
    cargo = params.scale_model().cargo
    undamped = params.Cargo(cargo.cable_length, 0.0, cargo.mass)
    t, th, _ = simulate_pendulum_on_fixed_tip(undamped, 1e-4, 20 * undamped.period)
    # Zero crossings upward, interpolated.
    i = np.nonzero((th[:-1] < 0) & (th[1:] >= 0))[0]
    crossings = t[i] - th[i] * (t[i + 1] - t[i]) / (th[i + 1] - th[i])
    period = np.mean(np.diff(crossings))
    assert period == pytest.approx(
        2 * np.pi * np.sqrt(cargo.cable_length / cargo.gravity), rel=1e-6
    )
    assert period == pytest.approx(1 / 0.495, rel=2e-3)  # the thesis's 0.495 Hz


def test_linear_drag_decays_at_mu():
    """theta'' + 2 mu theta' + w0^2 theta = 0: the envelope decays as exp(-mu t)."""
    cargo = params.Cargo(cable_length=1.0, damping=0.05, mass=1.0)
    t, th, _ = simulate_pendulum_on_fixed_tip(cargo, 1e-3, 10 * cargo.period)
    decrement = log_decrement(t, th)
    assert decrement["sigma"] == pytest.approx(cargo.damping, rel=1e-3)


def test_tip_acceleration_forces_the_pendulum_like_gravity_tilted():
    """A constant horizontal tip acceleration a tilts the equilibrium to atan(-a / g)."""
    cargo = params.Cargo(cable_length=2.0, damping=0.0, mass=1.0)
    a = 1.3
    theta_eq = np.arctan2(-a, cargo.gravity)
    assert cargo_angular_acceleration(
        theta_eq, 0.0, (0.0, 0.0), (a, 0.0), *_lmg(cargo)
    ) == pytest.approx(0.0, abs=1e-14)
    # Vertical tip acceleration scales gravity: (g + a_y) sin(theta) / l.
    th = 0.2
    assert cargo_angular_acceleration(th, 0.0, (0.0, 0.0), (0.0, a), *_lmg(cargo)) == pytest.approx(
        -(cargo.gravity + a) * np.sin(th) / cargo.cable_length, rel=1e-14
    )
    # Drag acts on the cargo's velocity normal to the cable, including the tip's.
    cd = params.Cargo(cable_length=2.0, damping=0.1, mass=1.0)
    assert cargo_angular_acceleration(0.0, 0.0, (0.5, 0.0), (0.0, 0.0), *_lmg(cd)) == pytest.approx(
        -2 * 0.1 * 0.5 / 2.0, rel=1e-14
    )


def test_outputs_and_autodiff_linearization():
    cargo = params.scale_model().cargo
    pendulum = CargoPendulum(cargo)
    assert pendulum.ToAutoDiffXd() is not None
    ctx = pendulum.CreateDefaultContext()
    pendulum.tip_input.FixValue(ctx, np.zeros(6))
    lin = Linearize(
        pendulum,
        ctx,
        input_port_index=pendulum.tip_input.get_index(),
        output_port_index=pendulum.cable_output.get_index(),
    )
    w0, mu, l = cargo.natural_frequency, cargo.damping, cargo.cable_length
    np.testing.assert_allclose(lin.A(), [[0, 1], [-(w0**2), -2 * mu]], rtol=1e-12)
    expected_B = np.zeros((2, 6))
    expected_B[1, 2] = -2 * mu / l  # x_p' through the drag
    expected_B[1, 4] = -1 / l  # x_p''
    np.testing.assert_allclose(lin.B(), expected_B, rtol=1e-12, atol=1e-15)
    # theta'' is an output, fed through from the tip acceleration.
    assert lin.D()[1 + 1, 4] == pytest.approx(-1 / l)
    pendulum.set_cable_state(ctx, 0.3, 0.1)
    pendulum.tip_input.FixValue(ctx, [1.0, 2.0, 0, 0, 0, 0])
    np.testing.assert_allclose(
        pendulum.cargo_position_output.Eval(ctx), [1.0 + l * np.sin(0.3), 2.0 - l * np.cos(0.3)]
    )


def test_rejects_non_positive_length():
    with pytest.raises(ValueError, match="cable_length"):
        params.Cargo(cable_length=0.0, damping=0.0, mass=1.0)
    with pytest.raises(ValueError, match="cable_length"):
        params.Cargo(cable_length=-3.0, damping=0.0, mass=1.0)
    with pytest.raises(ValueError, match="damping"):
        params.Cargo(cable_length=1.0, damping=-0.1, mass=1.0)
    with pytest.raises(TypeError, match="Cargo"):
        CargoPendulum(1.0)
