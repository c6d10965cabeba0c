"""DelayedFeedbackLaw (eqs 5.4, 5.14) and the DiscreteTimeDelay line."""

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import Linearize, LogVectorOutput

from cranedrake import params
from cranedrake.physics.kinematics import UnreachableTipTarget, tip_motion
from cranedrake.systems import DelayedFeedbackLaw, ShipMotionSource, make_cable_delay

CRANE = params.tacs1()
LAW = params.TACS_CONTROL


def _law_output(law, cable, roll):
    ctx = law.CreateDefaultContext()
    law.delayed_cable_input.FixValue(ctx, cable)
    law.roll_input.FixValue(ctx, roll)
    return law.boom_reference_output.Eval(ctx)


def test_reference_is_eq_5_14():
    law = DelayedFeedbackLaw(CRANE, LAW)
    b, l, k = CRANE.boom, CRANE.cargo.cable_length, LAW.gain
    theta_d, alpha = 0.2, 0.015
    beta = _law_output(law, [theta_d, 0.0, 0.0], [alpha, 0.0, 0.0])[0]
    expected = (
        np.arccos(
            (
                b.nominal_tip_x
                + k * l * np.sin(theta_d)
                - b.pivot_distance * np.cos(b.pivot_angle + alpha)
            )
            / b.length
        )
        - alpha
    )
    assert beta == pytest.approx(expected, rel=1e-14)
    # Zero delayed angle on a level ship: the nominal luff angle.
    assert _law_output(law, [0, 0, 0], [0, 0, 0])[0] == pytest.approx(b.luff_angle, rel=1e-14)


def test_reference_puts_the_tip_at_the_inertial_target_with_its_derivatives():
    """Feed the reference to the tip kinematics: x_p, x_p', x_p'' are those of eq 5.4."""
    law = DelayedFeedbackLaw(CRANE, LAW)
    b, kl = CRANE.boom, LAW.gain * CRANE.cargo.cable_length
    cable = np.array([0.3, -0.1, 0.05])
    roll = np.array([0.01, -0.02, 0.004])
    heave = np.array([0.2, 0.1, -0.3])
    ref = _law_output(law, cable, roll)
    tip = tip_motion(roll, heave, ref, b.pivot_distance, b.pivot_angle, b.length)
    th, thd, thdd = cable
    np.testing.assert_allclose(
        [tip[0], tip[2], tip[4]],
        [
            b.nominal_tip_x + kl * np.sin(th),
            kl * np.cos(th) * thd,
            kl * (np.cos(th) * thdd - np.sin(th) * thd**2),
        ],
        rtol=1e-12,
        atol=1e-12,
    )


def test_autodiff_linearization_of_the_law():
    law = DelayedFeedbackLaw(CRANE, LAW)
    assert law.ToAutoDiffXd() is not None
    ctx = law.CreateDefaultContext()
    law.delayed_cable_input.FixValue(ctx, np.zeros(3))
    law.roll_input.FixValue(ctx, np.zeros(3))
    lin = Linearize(
        law,
        ctx,
        input_port_index=law.delayed_cable_input.get_index(),
        output_port_index=law.boom_reference_output.get_index(),
    )
    # d beta / d theta_d = -k l / (L sin beta_0) at the nominal pose.
    b = CRANE.boom
    assert lin.D()[0, 0] == pytest.approx(
        -LAW.gain * CRANE.cargo.cable_length / (b.length * np.sin(b.luff_angle)), rel=1e-12
    )


def test_delay_line_lags_by_tau_to_tau_plus_h():
    feedback = params.DelayedFeedback(gain=0.1, delay=0.05, sample_period=0.01)
    builder = DiagramBuilder()
    ship = builder.AddSystem(ShipMotionSource(params.ShipMotion(roll=params.Harmonic(0.2, 1.0))))
    delay = builder.AddSystem(make_cable_delay(feedback))
    builder.Connect(ship.roll_output, delay.get_input_port())
    log = LogVectorOutput(delay.get_output_port(), builder, 0.001)
    diagram = builder.Build()
    sim = Simulator(diagram)
    sim.AdvanceTo(1.0)
    data = log.FindLog(sim.get_context())
    t, y = data.sample_times(), data.data()[0]
    w = 2 * np.pi
    # Off the sample instants, the output is the input of the last sample instant, tau earlier.
    mask = (t > 0.1) & (np.abs(t / 0.01 - np.round(t / 0.01)) > 0.05)
    t_k = np.floor(t[mask] / 0.01 + 1e-9) * 0.01
    np.testing.assert_allclose(y[mask], 0.2 * np.sin(w * (t_k - feedback.delay)), atol=1e-12)


def test_bad_gain_delay_and_reach_are_refused_with_named_parameters():
    with pytest.raises(ValueError, match=r"gain k must be in \(-1, 1\)"):
        params.DelayedFeedback(gain=1.0, delay=1.0)
    with pytest.raises(ValueError, match="gain k"):
        params.DelayedFeedback(gain=-1.5, delay=1.0)
    with pytest.raises(ValueError, match="delay tau must be a whole number"):
        params.DelayedFeedback(gain=0.1, delay=0.555, sample_period=0.01)
    with pytest.raises(ValueError, match="delay tau"):
        params.DelayedFeedback(gain=0.1, delay=0.0)
    with pytest.raises(ValueError, match="sample_period"):
        params.DelayedFeedback(gain=0.1, delay=1.0, sample_period=0.0)
    b = CRANE.boom
    with pytest.raises(ValueError, match="tip reference x_0 must lie within the boom's reach"):
        DelayedFeedbackLaw(CRANE, LAW, x0=b.pivot_distance * np.cos(b.pivot_angle) + b.length + 1)
    law = DelayedFeedbackLaw(CRANE, params.DelayedFeedback(0.99, 2.5))
    # theta_d = pi/2 asks the tip to move k l = 27 m outboard: past full reach.
    with pytest.raises(UnreachableTipTarget, match="beyond the boom's reach"):
        _law_output(law, [np.pi / 2, 0, 0], [0, 0, 0])
