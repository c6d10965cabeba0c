"""The crane diagram builder: configurations, initial conditions, energy, bad input."""

import numpy as np
import pytest
from scipy.special import ellipk

from cranedrake import params, stability
from cranedrake.builders import BoomDrive, build_crane_diagram, simulator_config
from cranedrake.metrics import log_decrement
from cranedrake.physics.kinematics import UnreachableTipTarget
from cranedrake.stability import linearization


def test_energy_conserved_still_ship_boom_fixed_100_periods():
    """No damping, still ship, boom fixed: the cargo's energy is constant to the integrator's
    tolerance over 100 periods, through the full diagram."""
    crane = params.tacs1()
    assert crane.cargo.damping == 0.0
    handles = build_crane_diagram(crane, params.ShipMotion(), None, BoomDrive.FIXED)
    accuracy = 1e-12
    run = handles.simulate(
        100 * crane.cargo.period,
        theta0=0.5,
        config=simulator_config("runge_kutta5", crane.cargo.period / 20, accuracy),
    )
    l, g = crane.cargo.cable_length, crane.cargo.gravity
    energy = 0.5 * l**2 * run.theta_dot**2 + g * l * (1 - np.cos(run.theta))
    drift = np.max(np.abs(energy - energy[0])) / energy[0]
    # Integrator tolerance: at most `accuracy` of relative local error in each step taken.
    assert drift < run.steps * accuracy
    # The large-amplitude period, independently: T = 4 sqrt(l / g) K(sin^2(theta0 / 2)) with
    # K the complete elliptic integral of the first kind (12.4 % longer than 2 pi sqrt(l/g) at
    # 0.5 rad). Measured from the downward zero crossings, interpolated linearly between samples.
    expected = 4 * np.sqrt(l / g) * ellipk(np.sin(0.25) ** 2)
    down = np.nonzero((run.theta[:-1] > 0) & (run.theta[1:] <= 0))[0]
    t0 = run.t[down] + run.theta[down] * (run.t[down + 1] - run.t[down]) / (
        run.theta[down] - run.theta[down + 1]
    )
    assert np.mean(np.diff(t0)) == pytest.approx(expected, rel=1e-6)
    # A fixed boom on a still ship: the tip does not move.
    assert np.ptp(run.tip_x) == 0.0 and np.ptp(run.tip_y) == 0.0


def test_pid_holds_the_boom_still_on_a_still_ship():
    crane = params.tacs1()
    handles = build_crane_diagram(crane, params.ShipMotion(), None, BoomDrive.PID)
    run = handles.simulate(60.0)
    assert np.max(np.abs(run.beta - crane.boom.luff_angle)) < 1e-9
    assert np.max(np.abs(run.theta)) < 1e-9


def test_ideal_boom_decays_at_the_rightmost_root_and_cancels_roll():
    """Released from a small seeded angle on a still ship, the cable swing under an ideal boom
    decays at the rate of the loop's rightmost characteristic root: Drake's linearization of
    the same sampled loop (h = 0.01 s), and the delay equation 5.6 with tau + h/2 (the held
    sample lags by h/2 on average). Then, in the resonant sea, the tip's inertial x is
    x_0 + k l sin(theta(t - tau)) exactly: the law cancels the roll (eq 5.14)."""
    crane, law = params.tacs1(), params.TACS_CONTROL
    theta0 = np.random.default_rng(2026).uniform(0.5e-3, 2e-3)
    run = build_crane_diagram(crane, params.ShipMotion(), law, BoomDrive.IDEAL).simulate(
        400.0, theta0=theta0
    )
    sigma = log_decrement(run.t, run.theta)["sigma"]
    sampled = linearization.sampled_rightmost_root(crane, law, BoomDrive.IDEAL).root
    assert sigma == pytest.approx(-sampled.real, rel=1e-4)
    w0 = crane.cargo.natural_frequency
    continuous = stability.rightmost_root(law.gain, law.delay + law.sample_period / 2, w0, 0.0)
    assert sigma == pytest.approx(-continuous.real, rel=1e-3)

    forced = build_crane_diagram(
        crane, params.tacs1_resonant_motion(crane), law, BoomDrive.IDEAL
    ).simulate(100.0, theta0=theta0)
    # The logger at t_k records the delay's output before its update at t_k: the sample of
    # t_(k - N - 1).
    lag = law.delay_steps + 1
    kl = law.gain * crane.cargo.cable_length
    np.testing.assert_allclose(
        forced.tip_x[lag:],
        crane.boom.nominal_tip_x + kl * np.sin(forced.theta[:-lag]),
        rtol=0,
        atol=1e-9,
    )


def test_initial_context_fills_the_delay_line_and_starts_the_boom_on_its_reference():
    crane = params.scale_model()
    handles = build_crane_diagram(
        crane, params.scale_model_resonant_motion(), params.SCALE_CONTROL, BoomDrive.PID
    )
    ctx = handles.initial_context(theta0=0.2)
    delay_ctx = handles.delay.GetMyContextFromRoot(ctx)
    history = delay_ctx.get_discrete_state(0).CopyToVector().reshape(-1, 3)
    assert history.shape[0] == params.SCALE_CONTROL.delay_steps + 1
    np.testing.assert_array_equal(history, np.tile([0.2, 0.0, 0.0], (history.shape[0], 1)))
    ref = handles.boom_reference.Eval(handles.law.GetMyContextFromRoot(ctx))
    state = handles.plant.boom_state_output.Eval(handles.plant.GetMyContextFromRoot(ctx))
    np.testing.assert_allclose(state, ref[:2])


def test_builder_rejects_inconsistent_configuration():
    crane = params.tacs1()
    with pytest.raises(ValueError, match="drive"):
        build_crane_diagram(crane, params.ShipMotion(), params.TACS_CONTROL, BoomDrive.FIXED)
    with pytest.raises(ValueError, match="horizon"):
        build_crane_diagram(crane, params.ShipMotion()).simulate(-1.0)
    with pytest.raises(ValueError):
        build_crane_diagram(crane, params.ShipMotion(), drive="wobbly")


def test_unreachable_target_during_a_run_stops_with_a_clear_error():
    """A hoist so long that k l sin(theta) pushes the tip past full reach."""
    crane = params.scale_model()
    long_cargo = params.Cargo(cable_length=3.0, damping=0.01, mass=crane.cargo.mass)
    long_crane = params.Crane(crane.boom, long_cargo, crane.pid)
    handles = build_crane_diagram(
        long_crane, params.ShipMotion(), params.DelayedFeedback(0.9, 0.5, 0.005), BoomDrive.IDEAL
    )
    with pytest.raises(UnreachableTipTarget, match="beyond the boom's reach"):
        handles.simulate(5.0, theta0=0.6)


@pytest.mark.parametrize(
    "drive, controlled",
    [
        (BoomDrive.FIXED, False),
        (BoomDrive.PID, False),
        (BoomDrive.IDEAL, True),
        (BoomDrive.PID, True),
    ],
)
def test_whole_diagram_converts_to_autodiff(drive, controlled):
    crane = params.scale_model()
    feedback = params.SCALE_CONTROL if controlled else None
    handles = build_crane_diagram(crane, params.scale_model_resonant_motion(), feedback, drive)
    assert handles.diagram.ToAutoDiffXd() is not None
    assert (
        handles.diagram.GetSubsystemByName("ship_motion") is handles.ship.roll_output.get_system()
    )
    assert handles.diagram.HasSubsystemNamed("cable_delay") == controlled
