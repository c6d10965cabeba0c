"""The 3-D batch engine against the 3-D Drake diagram it must equal, and against itself
interpreted."""

import math

import numpy as np
import pytest

from cranedrake import params, seas
from cranedrake.builders.crane3d import build_crane3d_diagram
from cranedrake.builders.parts import simulator_config
from cranedrake.lanes.crane3d import STATISTICS, run_batch3d
from cranedrake.lanes.crane3d_inputs import Lane3d
from cranedrake.lanes.planar import HAVE_NUMBA
from cranedrake.seas.ship_motion import motion_at_point, planar_crane_motion, realise

H = 0.05
HORIZON = 200.0


def _lanes():
    """Four scenarios: both laws in an oblique irregular sea, the luff law alone in harmonics,
    the slew law alone with tight drive limits (the rate and the torque saturate), and the
    uncontrolled crane held by its servos."""
    table = seas.tacs1_proxy()
    out = []
    for i, (slew, luff_k, slew_k, tight) in enumerate(
        (
            (0.4, 0.1, 0.05, False),
            (-0.3, 0.2, None, False),
            (0.8, None, 0.1, True),
            (0.0, None, None, False),
        )
    ):
        crane = params.tacs1_3d(slew_angle=slew)
        if tight:
            lim = crane.limits  # the luff torque just above the static moment's
            crane = params.tacs1_3d(
                slew_angle=slew,
                limits=params.ActuatorLimits(
                    luff_rate=0.004,
                    luff_torque=0.7 * lim.luff_torque,
                    slew_rate=0.003,
                    slew_torque=0.2 * lim.slew_torque,
                ),
            )
        c = crane.crane.cargo
        tau = round(0.25 * c.period / H) * H
        laws = [None if k is None else params.DelayedFeedback(k, tau, H) for k in (luff_k, slew_k)]
        feedback = None if laws == [None, None] else params.SwingFeedback(*laws)
        if i % 2 == 0:
            sea = seas.SeaState(hs=1.5, tp=9.0, heading=math.radians(120), components=40, seed=i)
            motion = planar_crane_motion(
                motion_at_point(realise(sea), table, (params.TACS_CRANE2_POSITION[0], 0.0, 0.0))
            )
        else:
            f0 = c.natural_frequency_hz
            motion = params.ShipMotion(
                roll=params.Harmonic(math.radians(1.0), f0, 0.2),
                pitch=params.Harmonic(math.radians(0.5), f0 * 1.1, 1.0),
                heave=params.Harmonic(0.3, 2 * f0, 0.3),
            )
        out.append(Lane3d(crane, motion, feedback, theta0=0.02 * (i - 1), phi0=-0.01 * i))
    return out


@pytest.fixture(scope="module")
def batch():
    return run_batch3d(_lanes(), HORIZON, sample_period=H, history_every=1)


@pytest.mark.skipif(not HAVE_NUMBA, reason="numba is not installed")
@pytest.mark.parametrize("index", range(4))
def test_lanes_match_the_3d_diagram(batch, index):
    """theta(t) and phi_c(t) within 1e-6 rad over 200 s; the drives' saturation times, the
    smallest clearance and the absence of a strike as the diagram's."""
    lane = _lanes()[index]
    d = build_crane3d_diagram(lane.crane, lane.motion, lane.feedback, log_period=H)
    run = d.simulate(
        HORIZON,
        theta0=lane.theta0,
        phi0=lane.phi0,
        config=simulator_config("runge_kutta3", H, None),
    )
    assert run.theta.shape == batch.theta[index].shape
    assert np.max(np.abs(run.theta)) > 1e-3 and np.max(np.abs(run.phi)) > 1e-3
    assert np.max(np.abs(batch.theta[index] - run.theta)) < 1e-6
    assert np.max(np.abs(batch.phi[index] - run.phi)) < 1e-6
    assert np.max(np.abs(batch.sigma[index] - run.sigma)) < 1e-6
    assert np.max(np.abs(batch.beta[index] - run.beta)) < 1e-6
    for key, value in run.events.items():
        if key.endswith("saturated_s"):
            assert batch.stats[index, STATISTICS.index(key)] == pytest.approx(value, abs=1.01 * H)
    assert batch.min_boom_clearance[index] == pytest.approx(
        run.events["min_boom_clearance_m"], rel=1e-9
    )
    assert np.isnan(batch.strike_time[index]) and run.strike_time is None
    if index == 2:  # the tight limits do bite
        assert run.events["slew_rate_saturated_s"] > 1.0
        assert (
            run.events["luff_torque_saturated_s"] > 0.0 or run.events["luff_rate_saturated_s"] > 0.0
        )


def test_statistics_are_the_history_s(batch):
    th, ph = batch.theta, batch.phi
    assert np.allclose(batch.peak_theta, np.max(np.abs(th), axis=1), rtol=1e-12)
    assert np.allclose(batch.significant_phi, 2 * np.std(ph, axis=1), rtol=1e-9)
    assert np.allclose(batch.luff_travel, np.ptp(batch.beta, axis=1), rtol=1e-12)
    assert np.allclose(batch.slew_travel, np.ptp(batch.sigma, axis=1), rtol=1e-12)


def test_compiled_equals_interpreted():
    lanes = _lanes()[:2]
    interpreted = run_batch3d(lanes, 10.0, sample_period=H, history_every=1, compiled=False)
    if HAVE_NUMBA:
        compiled = run_batch3d(lanes, 10.0, sample_period=H, history_every=1)
        assert np.allclose(compiled.theta, interpreted.theta, rtol=0, atol=1e-12)
        assert np.allclose(compiled.phi, interpreted.phi, rtol=0, atol=1e-12)


@pytest.mark.skipif(not HAVE_NUMBA, reason="numba is not installed")
def test_a_strike_at_the_diagram_s_time_and_an_unreachable_lane():
    """With the boom luffed to 60 deg, Fig 6.3's resonant sea swings the uncontrolled cargo
    into the boom (as Fig 6.4's scale model at 60 deg); a law with k = 0.9 released far out
    asks for a tip beyond reach."""
    crane = params.tacs1_3d(luff_angle=math.radians(60.0))
    sea = params.tacs1_resonant_motion(crane.crane)
    strike = Lane3d(crane, sea, None, theta0=0.3)
    far = Lane3d(
        crane,
        params.ShipMotion(),
        params.SwingFeedback(params.DelayedFeedback(0.9, 2.5, H)),
        theta0=1.2,
    )
    res = run_batch3d([strike, far], 100.0, sample_period=H)
    run = build_crane3d_diagram(crane, sea, None, log_period=H).simulate(
        100.0, theta0=0.3, config=simulator_config("runge_kutta3", H, None)
    )
    assert run.strike_time is not None
    assert res.strike_time[0] == pytest.approx(run.strike_time, abs=1e-9)
    assert res.unreachable.tolist() == [False, True]


def test_bad_lanes_name_the_parameter():
    crane = params.tacs1_3d()
    with pytest.raises(ValueError, match="lanes must be a non-empty list of Lane3d"):
        run_batch3d([], 10.0, sample_period=H)
    two = [
        Lane3d(
            crane, params.ShipMotion(), params.SwingFeedback(params.DelayedFeedback(0.1, 2.5, h))
        )
        for h in (0.05, 0.01)
    ]
    with pytest.raises(ValueError, match="one sample period h for every lane"):
        run_batch3d(two, 10.0)
    with pytest.raises(ValueError, match="horizon must be a whole number"):
        run_batch3d(two[:1], 10.001)
