"""Carpal-wrist kinematics: IK closed form, FK by numerical closure, round trips, twist,
workspace, and the IK/FK systems."""

import numpy as np
import pytest
from pydrake.autodiffutils import AutoDiffXd, InitializeAutoDiff

from cranedrake import params
from cranedrake.physics import carpal_wrist as cw
from cranedrake.physics.rotation import rotation_matrix
from cranedrake.systems import WristForwardKinematics, WristInverseKinematics

WRIST = params.PLATFORM_WRIST


def _normal(tilt, azimuth):
    return np.array([np.sin(tilt) * np.cos(azimuth), np.sin(tilt) * np.sin(azimuth), np.cos(tilt)])


def test_platform_dimensions_and_home_pose():
    assert WRIST.base_length == pytest.approx(4.724 * 0.0254, rel=2e-4)  # 4.724 in
    a = cw.inverse_kinematics(np.array([0, 0, 1.0]), WRIST.home_plunge, WRIST)
    np.testing.assert_allclose(a, np.arcsin(0.875), rtol=1e-14)
    m = cw.midjoints(a, WRIST)
    np.testing.assert_allclose(m[:, 2], WRIST.home_plunge, rtol=1e-14)  # in the midplane
    assert np.all(np.hypot(m[:, 0], m[:, 1]) > WRIST.base_length)  # outward-leaning


def test_round_trip_over_random_poses_up_to_20_deg():
    rng = np.random.default_rng(11)
    for _ in range(40):
        d3 = _normal(rng.uniform(0, np.radians(20)), rng.uniform(0, 2 * np.pi))
        plunge = WRIST.home_plunge * rng.uniform(0.85, 1.05)
        legs = cw.inverse_kinematics(d3, plunge, WRIST)
        numeric = cw.forward_kinematics(legs, WRIST)
        closed = cw.forward_kinematics_midplane(legs, WRIST)
        np.testing.assert_allclose(numeric.normal, d3, atol=1e-11)
        assert numeric.plunge == pytest.approx(plunge, rel=1e-11)
        np.testing.assert_allclose(numeric.rotation, closed.rotation, atol=1e-11)
        np.testing.assert_allclose(numeric.origin, plunge * (np.array([0, 0, 1]) + d3), atol=1e-12)
        # The numerical closure finds the mirror-symmetric assembly: distal legs = basal legs.
        np.testing.assert_allclose(numeric.distal_leg_angles, legs, atol=1e-10)
        np.testing.assert_allclose(
            cw.inverse_kinematics(numeric.normal, numeric.plunge, WRIST), legs, atol=1e-10
        )


def test_twist_error_of_a_tilt_is_zero_and_of_a_yawed_rotation_is_the_yaw():
    # Roll and pitch in proportion: a rotation about a fixed horizontal axis, twist-free.
    axis = np.array([0.6, 0.8, 0.0])
    ang = np.radians(10)
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    body_axes = np.eye(3) + np.sin(ang) * K + (1 - np.cos(ang)) * K @ K  # columns in B
    assert abs(cw.twist_error(body_axes.T)) < 1e-14
    # A pure yaw of 5 deg: the deck stays level, the wrist cannot yaw.
    assert cw.twist_error(rotation_matrix(0.0, 0.0, np.radians(5))) == pytest.approx(
        np.radians(5), rel=1e-12
    )
    # Roll phi and pitch theta together (3-2-1, zero yaw): the body's rotation is the
    # quaternion q = q_y(theta) q_x(phi) = (c c, c s_phi, s_theta c, -s_theta s_phi) in half
    # angles; its twist about the deck normal (swing-twist decomposition q = swing twist) is
    # 2 atan2(q_z, q_w) = -2 atan(tan(theta/2) tan(phi/2)): second order, sign of -phi theta.
    for phi, theta in ((2.0, 1.0), (-2.0, 1.0), (10.0, -5.0), (1.0, 2.0)):
        phi, theta = np.radians(phi), np.radians(theta)
        expected = -2 * np.arctan(np.tan(theta / 2) * np.tan(phi / 2))
        assert cw.twist_error(rotation_matrix(phi, theta, 0.0)) == pytest.approx(
            expected, rel=1e-12
        )


def test_outside_the_workspace_raises_naming_the_leg():
    with pytest.raises(cw.OutsideWorkspace, match="leg .* cannot reach the midplane"):
        cw.inverse_kinematics(np.array([0, 0, 1.0]), 1.01 * WRIST.leg_length, WRIST)
    wide = params.CarpalWrist(WRIST.leg_length, 0.667, 0.875)
    assert np.degrees(cw.max_tilt(wide, 0.875)) < 30
    with pytest.raises(cw.OutsideWorkspace):
        cw.inverse_kinematics(_normal(np.radians(40), 0.3), wide.home_plunge, wide)
    with pytest.raises(ValueError, match="base_ratio"):
        params.CarpalWrist(0.3, 1.2, 0.8)


def test_ik_system_and_autodiff_jacobian():
    ik = WristInverseKinematics(WRIST)
    d3, plunge = _normal(np.radians(8), 1.0), 0.95 * WRIST.home_plunge
    ctx = ik.CreateDefaultContext()
    ik.deck_normal_input.FixValue(ctx, d3)
    ik.plunge_input.FixValue(ctx, [plunge])
    np.testing.assert_allclose(
        ik.leg_angles_output.Eval(ctx), cw.inverse_kinematics(d3, plunge, WRIST), rtol=1e-15
    )
    ad = ik.ToAutoDiffXd()
    ctx_ad = ad.CreateDefaultContext()
    x = InitializeAutoDiff(np.array([plunge]))
    ad.GetInputPort("deck_normal").FixValue(ctx_ad, np.array([AutoDiffXd(v) for v in d3]))
    ad.GetInputPort("plunge").FixValue(ctx_ad, x[:, 0])
    legs = ad.GetOutputPort("leg_angles").Eval(ctx_ad)
    h = 1e-7
    fd = (
        cw.inverse_kinematics(d3, plunge + h, WRIST) - cw.inverse_kinematics(d3, plunge - h, WRIST)
    ) / (2 * h)
    np.testing.assert_allclose([leg.derivatives()[0] for leg in legs], fd, rtol=1e-6)


def test_wiring_fk_system_passes_ports_to_the_function():
    """A wiring test: the system around ``forward_kinematics_midplane``."""
    fk = WristForwardKinematics(WRIST)
    legs = cw.inverse_kinematics(_normal(np.radians(12), 2.0), WRIST.home_plunge, WRIST)
    ctx = fk.CreateDefaultContext()
    fk.leg_angles_input.FixValue(ctx, legs)
    pose = cw.forward_kinematics_midplane(legs, WRIST)
    np.testing.assert_allclose(fk.deck_normal_output.Eval(ctx), pose.normal, atol=1e-12)
    assert fk.plunge_output.Eval(ctx)[0] == pytest.approx(pose.plunge, rel=1e-12)
    np.testing.assert_allclose(fk.deck_origin_output.Eval(ctx), pose.origin, atol=1e-12)
