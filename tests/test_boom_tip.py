"""BoomTipKinematics and the kinematics functions: eq 5.12, derivatives, AutoDiff."""

import numpy as np
import pytest
from pydrake.autodiffutils import AutoDiffXd

from cranedrake import params
from cranedrake.physics.kinematics import luff_for_tip_x, tip_motion
from cranedrake.systems import BoomTipKinematics

BOOM = params.tacs1().boom


def _trajectory(t):
    """A smooth test motion: roll, heave and boom angle with their derivatives."""
    roll = (0.05 * np.sin(0.7 * t), 0.035 * np.cos(0.7 * t), -0.0245 * np.sin(0.7 * t))
    heave = (0.4 * np.sin(1.3 * t + 1), 0.52 * np.cos(1.3 * t + 1), -0.676 * np.sin(1.3 * t + 1))
    boom = (0.5 + 0.1 * np.sin(0.9 * t), 0.09 * np.cos(0.9 * t), -0.081 * np.sin(0.9 * t))
    return roll, heave, boom


def test_tip_position_is_eq_5_12_and_derivatives_are_consistent():
    d, phi, L = BOOM.pivot_distance, BOOM.pivot_angle, BOOM.length
    t, dt = 2.3, 1e-5
    roll, heave, boom = _trajectory(t)
    tip = tip_motion(roll, heave, boom, d, phi, L)
    assert tip[0] == pytest.approx(
        d * np.cos(phi + roll[0]) + L * np.cos(boom[0] + roll[0]), rel=1e-14
    )  # eq 5.12
    assert tip[1] == pytest.approx(
        heave[0] + d * np.sin(phi + roll[0]) + L * np.sin(boom[0] + roll[0]), rel=1e-14
    )
    lo = np.array(tip_motion(*_trajectory(t - dt), d, phi, L))
    hi = np.array(tip_motion(*_trajectory(t + dt), d, phi, L))
    np.testing.assert_allclose(
        (hi[:4] - lo[:4]) / (2 * dt), np.array(tip)[2:], rtol=1e-7, atol=1e-9
    )


def test_luff_for_tip_x_inverts_eq_5_12_with_its_derivatives():
    d, phi, L = BOOM.pivot_distance, BOOM.pivot_angle, BOOM.length
    t = 1.1

    def traj(t):
        roll, heave, boom = _trajectory(t)
        x = tip_motion(roll, heave, boom, d, phi, L)
        return roll, boom, (x[0], x[2], x[4])

    roll, boom, tip_x = traj(t)
    np.testing.assert_allclose(luff_for_tip_x(tip_x, roll, d, phi, L), boom, rtol=1e-9, atol=1e-12)


def test_wiring_system_passes_ports_to_tip_motion_and_converts_to_autodiff():
    """A wiring test: the system hands its ports to the function it wraps."""
    system = BoomTipKinematics(BOOM)
    ctx = system.CreateDefaultContext()
    roll, heave, boom = _trajectory(0.8)
    system.roll_input.FixValue(ctx, roll)
    system.heave_input.FixValue(ctx, heave)
    system.sway_input.FixValue(ctx, np.zeros(3))
    system.boom_input.FixValue(ctx, boom)
    np.testing.assert_allclose(
        system.tip_output.Eval(ctx),
        tip_motion(roll, heave, boom, BOOM.pivot_distance, BOOM.pivot_angle, BOOM.length),
        rtol=1e-15,
    )
    ad = system.ToAutoDiffXd()
    ctx_ad = ad.CreateDefaultContext()
    x = AutoDiffXd(boom[0], np.array([1.0]))
    ad.GetInputPort("roll").FixValue(ctx_ad, np.array([AutoDiffXd(v) for v in roll]))
    ad.GetInputPort("heave").FixValue(ctx_ad, np.array([AutoDiffXd(v) for v in heave]))
    ad.GetInputPort("sway").FixValue(ctx_ad, np.array([AutoDiffXd(0.0)] * 3))
    ad.GetInputPort("boom").FixValue(
        ctx_ad, np.array([x, AutoDiffXd(boom[1]), AutoDiffXd(boom[2])])
    )
    tip_x = ad.GetOutputPort("tip").Eval(ctx_ad)[0]
    # d x_p / d beta = -L sin(alpha + beta)
    assert tip_x.derivatives()[0] == pytest.approx(
        -BOOM.length * np.sin(roll[0] + boom[0]), rel=1e-14
    )
