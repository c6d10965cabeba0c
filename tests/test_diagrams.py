"""The crane diagram builder: configurations, initial conditions, energy, bad input."""

import numpy as np
import pytest

from cranedrake import params
from cranedrake.diagrams import BoomDrive, build_crane_diagram
from cranedrake.kinematics import UnreachableTipTarget
from cranedrake.metrics import peak, reduction_pct


def test_energy_conserved_still_ship_boom_fixed_100_periods():
    """No damping, still ship, boom fixed: the cargo's energy is constant to the integrator's
    tolerance over 100 periods, through the full diagram."""
    crane = params.tacs1()
    assert crane.cargo.damping == 0.0
    handles = build_crane_diagram(crane, params.ShipMotion(), None, BoomDrive.FIXED)
    accuracy = 1e-12
    run = handles.simulate(100 * crane.cargo.period, theta0=0.5, accuracy=accuracy,
                           integrator="runge_kutta5")
    l, g = crane.cargo.cable_length, crane.cargo.gravity
    energy = 0.5 * l**2 * run.theta_dot**2 + g * l * (1 - np.cos(run.theta))
    drift = np.max(np.abs(energy - energy[0])) / energy[0]
    # Integrator tolerance: at most `accuracy` of relative local error in each step taken.
    assert drift < run.steps * accuracy
    assert peak(run.theta) == pytest.approx(0.5, rel=1e-6)
    # A fixed boom on a still ship: the tip does not move.
    assert np.ptp(run.tip[0]) == 0.0 and np.ptp(run.tip[1]) == 0.0


def test_pid_holds_the_boom_still_on_a_still_ship():
    crane = params.tacs1()
    handles = build_crane_diagram(crane, params.ShipMotion(), None, BoomDrive.PID)
    run = handles.simulate(60.0)
    assert np.max(np.abs(run.beta - crane.boom.luff_angle)) < 1e-9
    assert np.max(np.abs(run.theta)) < 1e-9


def test_controlled_tacs_beats_95_percent_peak_reduction():
    crane = params.tacs1()
    motion = params.tacs1_resonant_motion(crane)
    unc = build_crane_diagram(crane, motion, None, BoomDrive.FIXED).simulate(600.0)
    ctl = build_crane_diagram(crane, motion, params.TACS_CONTROL, BoomDrive.PID).simulate(600.0)
    assert reduction_pct(peak(unc.theta), peak(ctl.theta)) > 95.0
    # The boom moves, by a few degrees: the control is doing the work.
    assert 0.03 < np.ptp(ctl.beta) < 0.12


def test_ideal_boom_cancels_roll_forcing():
    """With the boom tip held at an inertial x, roll cannot force the cargo horizontally: the
    tip's x stays at x_0 while the cable hangs still (the heave's parametric forcing needs a
    seed, and there is none)."""
    crane = params.tacs1()
    motion = params.tacs1_resonant_motion(crane)
    run = build_crane_diagram(crane, motion, params.TACS_CONTROL, BoomDrive.IDEAL).simulate(100.0)
    np.testing.assert_allclose(run.tip[0], crane.boom.nominal_tip_x, atol=1e-9)
    assert peak(run.theta) < 1e-12


def test_initial_context_fills_the_delay_line_and_starts_the_boom_on_its_reference():
    crane = params.scale_model()
    handles = build_crane_diagram(crane, params.scale_model_resonant_motion(),
                                  params.SCALE_CONTROL, BoomDrive.PID)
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
    handles = build_crane_diagram(long_crane, params.ShipMotion(),
                                  params.DelayedFeedback(0.9, 0.5, 0.005), BoomDrive.IDEAL)
    with pytest.raises(UnreachableTipTarget, match="beyond the boom's reach"):
        handles.simulate(5.0, theta0=0.6)


@pytest.mark.parametrize("drive, controlled", [(BoomDrive.FIXED, False), (BoomDrive.PID, False),
                                               (BoomDrive.IDEAL, True), (BoomDrive.PID, True)])
def test_whole_diagram_converts_to_autodiff(drive, controlled):
    crane = params.scale_model()
    feedback = params.SCALE_CONTROL if controlled else None
    handles = build_crane_diagram(crane, params.scale_model_resonant_motion(), feedback, drive)
    assert handles.diagram.ToAutoDiffXd() is not None
    names = {s.get_name() for s in handles.diagram.GetSystems()}
    assert "ship_motion" in names
    assert ("cable_delay" in names) == controlled
