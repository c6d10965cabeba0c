"""PlatformPose (eqs 3.36-3.41): heave, rotation about the simulated CG, parasitic motion."""

import numpy as np
import pytest
from pydrake.systems.primitives import Linearize

from cranedrake import params
from cranedrake.physics.rotation import rotation_matrix
from cranedrake.systems import PlatformPose, platform_pose

WRIST = params.PLATFORM_WRIST
P0 = WRIST.home_plunge


def test_home_and_pure_heave():
    plunge, d3, parasitic = platform_pose(0.0, np.eye(3), WRIST, (0.0, 0.0))
    assert plunge == pytest.approx(P0)
    np.testing.assert_allclose(d3, [0, 0, 1])
    # Heave h raises the deck's origin (at 2 p_d) by h: the plunge grows by h / 2.
    plunge, _, parasitic = platform_pose(0.01, np.eye(3), WRIST, (0.05, 0.02))
    assert plunge == pytest.approx(P0 + 0.005, rel=1e-14)
    np.testing.assert_allclose(parasitic, [0, 0], atol=1e-16)


def test_rotation_about_the_cg_moves_the_deck_origin_as_a_rigid_body():
    """The deck origin the wrist makes, p_d (b3 + d3), has the height eq 3.37 asks; the
    horizontal rest is the parasitic surge and sway, second order in the tilt."""
    cg = (0.1, -0.05)
    for tilt in (np.radians(2), np.radians(4)):
        R = rotation_matrix(tilt, 0.5 * tilt, 0.0)
        plunge, d3, (surge, sway) = platform_pose(0.003, R, WRIST, cg)
        origin_asked = np.array([cg[0], cg[1], P0 + 0.003]) + R.T @ np.array([-cg[0], -cg[1], P0])
        origin_made = plunge * (np.array([0, 0, 1.0]) + d3)
        assert origin_made[2] == pytest.approx(origin_asked[2], rel=1e-14)
        np.testing.assert_allclose(origin_made[:2] - origin_asked[:2], [surge, sway], atol=1e-15)
        np.testing.assert_allclose(d3, R[2, :])
    # CG at the wrist centre: rotating about it is the wrist's own motion, no parasitic
    # translation; heave h then adds h d3_xy / (1 + d3_z) sideways (eq 3.41's admission).
    R = rotation_matrix(0.04, 0.02, 0.0)
    assert np.hypot(*platform_pose(0.0, R, WRIST, (0, 0))[2]) < 1e-16
    h = 0.01
    _, d3, parasitic = platform_pose(h, R, WRIST, (0, 0))
    np.testing.assert_allclose(parasitic, h * d3[:2] / (1 + d3[2]), rtol=1e-12)


def test_wiring_system_passes_ports_to_platform_pose_and_autodiff():
    """A wiring test of the system around ``platform_pose`` (checked above), and AutoDiff."""
    pose = PlatformPose(WRIST, (0.02, 0.03))
    ctx = pose.CreateDefaultContext()
    R = rotation_matrix(0.03, -0.02, 0.01)
    pose.heave_input.FixValue(ctx, [0.004, 0.0, 0.0])
    pose.rotation_input.FixValue(ctx, R.reshape(9))
    plunge, d3, par = platform_pose(0.004, R, WRIST, (0.02, 0.03))
    assert pose.plunge_output.Eval(ctx)[0] == pytest.approx(plunge)
    np.testing.assert_allclose(pose.deck_normal_output.Eval(ctx), d3)
    np.testing.assert_allclose(pose.parasitic_output.Eval(ctx), par)
    assert pose.ToAutoDiffXd() is not None
    lin = Linearize(
        pose,
        ctx,
        input_port_index=pose.heave_input.get_index(),
        output_port_index=pose.plunge_output.get_index(),
    )
    assert lin.D()[0, 0] == pytest.approx(1.0 / (1.0 + R[2, 2]), rel=1e-12)
