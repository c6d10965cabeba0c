"""The platform diagram: still sea, short Fig 4.9 run."""

import numpy as np

from cranedrake import params
from cranedrake.builders import build_platform_diagram
from cranedrake.figures.fig4_9 import MOTION
from cranedrake.physics.carpal_wrist import home_leg_angle


def test_still_sea_keeps_the_legs_home():
    handles = build_platform_diagram(params.ShipMotion())
    logs = handles.simulate(0.5)
    np.testing.assert_allclose(
        logs["actual_legs"], home_leg_angle(params.PLATFORM_WRIST), atol=1e-12
    )


def test_tracks_the_fig_4_9_motion():
    handles = build_platform_diagram(MOTION)
    logs = handles.simulate(3.0)
    err = np.abs(logs["actual_legs"] - logs["desired_legs"])
    # The PD loop (58 rad/s, zeta 0.67) lags a 0.5-1 Hz reference of ~5 deg amplitude by a
    # few hundredths of its swing.
    swing = np.ptp(logs["desired_legs"], axis=1)
    assert np.all(err.max(axis=1) < 0.1 * swing)
    assert np.all(err.max(axis=1) > 0)
    cosang = np.sum(logs["achieved_normal"] * logs["desired_normal"], axis=0)
    assert np.max(np.arccos(np.clip(cosang, -1, 1))) < 0.01
