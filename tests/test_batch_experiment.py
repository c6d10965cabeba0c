"""The scale experiment's lanes against the experiment diagram they must equal, and the
compiled kernel against itself interpreted."""

import math

import numpy as np
import pytest

from cranedrake import params
from cranedrake.builders import build_scale_experiment
from cranedrake.calibration.experiment import CALIBRATED, NOMINAL
from cranedrake.lanes import experiment as be
from cranedrake.lanes import experiment_inputs as bi
from cranedrake.lanes.planar import HAVE_NUMBA
from cranedrake.physics.kinematics import UnreachableTipTarget

MOTION = params.scale_model_resonant_motion()


def _lane(unknowns, drive="pid", feedback=params.SCALE_CONTROL, theta0=0.0, **sensors):
    return bi.ExperimentLane(
        unknowns.crane(), unknowns.sensors(**sensors), unknowns.servo(), feedback, drive, theta0
    )


def _diagram(lane, horizon):
    return build_scale_experiment(
        lane.crane, MOTION, lane.feedback, lane.sensors, lane.servo, drive=lane.drive
    ).simulate(horizon, theta0=lane.theta0)


@pytest.mark.parametrize("case", ["pid, calibrated", "computed torque, nominal"])
def test_interpreted_lanes_are_the_diagram_bit_for_bit(case):
    """The calibrated model on its PID, and the computed-torque drive on the nominal model,
    both with the tilt sensor's seeded noise, quantized encoders, stick-slip friction and the
    servo's lag: the interpreted kernel gives the diagram's logged theta and beta to the last
    bit over 2.5 s (measured: 0.0; the bound leaves a few ulps)."""
    lane = (
        _lane(CALIBRATED)
        if case.startswith("pid")
        else _lane(NOMINAL, "computed_torque", noise_seed=3)
    )
    result = be.run_experiment_lanes([lane], MOTION, 2.5, history_every=1, compiled=False)
    run = _diagram(lane, 2.5)
    assert result.theta.shape[1] == run.theta.size
    np.testing.assert_allclose(result.theta[0], run.theta, rtol=0, atol=1e-15)
    np.testing.assert_allclose(result.beta[0], run.beta, rtol=0, atol=1e-15)
    np.testing.assert_allclose(result.t, run.t, rtol=0, atol=1e-12)


@pytest.mark.skipif(not HAVE_NUMBA, reason="numba is not installed")
def test_compiled_equals_interpreted_until_libm_parts_ways_with_numpy():
    """numba's arccos is the C library's, numpy's its own: they differ in the last bit for
    about one argument in ten, and this quantized, noisy, stick-slip loop amplifies that
    (measured: the compiled lane leaves the interpreted one by 1e-12 rad after 4.9 s, by 0.017
    rad at 30 s, as the diagram leaves itself for a 1e-15 rad change of theta0). Over 2 s
    they agree to 1e-12; the statistics are the history's."""
    lanes = [
        _lane(CALIBRATED),
        _lane(NOMINAL, "computed_torque"),
        _lane(CALIBRATED, noise_seed=5, tilt_noise=None),
    ]
    fast = be.run_experiment_lanes(lanes, MOTION, 2.0, history_every=1)
    slow = be.run_experiment_lanes(lanes, MOTION, 2.0, history_every=1, compiled=False)
    np.testing.assert_allclose(fast.theta, slow.theta, rtol=0, atol=1e-12)
    np.testing.assert_allclose(fast.stats, slow.stats, rtol=0, atol=1e-12)
    for i in range(len(lanes)):
        out = fast.outcome(i)
        late = fast.t >= 1.0
        assert out["peak_rad"] == pytest.approx(np.max(np.abs(fast.theta[i])), abs=1e-15)
        assert out["steady_rad"] == pytest.approx(np.max(np.abs(fast.theta[i, late])), abs=1e-15)
        assert out["boom_pp_rad"] == pytest.approx(np.ptp(fast.beta[i]), abs=1e-15)
        assert out["boom_pp_steady_rad"] == pytest.approx(np.ptp(fast.beta[i, late]), abs=1e-15)
        assert out["rms_rad"] == pytest.approx(np.sqrt(np.mean(fast.theta[i] ** 2)), rel=1e-12)
        assert out["strike_time_s"] is None and not out["unreachable"]


def test_a_strike_and_a_target_beyond_reach_are_the_diagrams():
    """Positive feedback (k = -0.9) swings the cargo up: from 0.1 rad it strikes the boom at
    the diagram's time; from 0.2 rad the law asks for a tip beyond reach, which the diagram
    raises and the lane flags (NaN), the other lanes going on."""
    up = params.DelayedFeedback(-0.9, 0.55, 0.005)
    strike, beyond = (
        _lane(CALIBRATED, feedback=up, theta0=0.1),
        _lane(CALIBRATED, feedback=up, theta0=0.2),
    )
    result = be.run_experiment_lanes(
        [strike, beyond, _lane(CALIBRATED)], MOTION, 7.0, compiled=False
    )
    run = _diagram(strike, 7.0)
    assert run.strike_time is not None
    assert result.outcome(0)["strike_time_s"] == pytest.approx(run.strike_time, abs=1e-12)
    assert math.isnan(result.outcome(0)["steady_rad"])  # struck before the second half
    with pytest.raises(UnreachableTipTarget):
        _diagram(beyond, 7.0)
    assert result.unreachable.tolist() == [False, True, False]
    assert math.isnan(result.outcome(1)["peak_rad"]) and result.outcome(2)["peak_rad"] > 0


def test_the_deck_record_is_the_experiment_diagram_s_deck():
    """The platform alone, stepped through the experiment's instants, gives the deck motion
    the whole experiment diagram's plant sees (bit for bit: nothing on the deck acts back)."""
    deck = bi.deck_record(MOTION, 0.3, CALIBRATED.crane(), (0.005, 0.05, bi.LOG_PERIOD))
    assert deck.shape == (301, 9)
    lane = _lane(CALIBRATED)
    run = _diagram(lane, 0.3)
    # The logger's roll at t_k is the deck's before that instant's update.
    np.testing.assert_array_equal(run.signals["roll"], deck[::5, 0])
    # The platform follows its commanded 1 deg roll at 0.5 Hz from home to within a tenth of
    # the amplitude (measured: 0.0014 rad over the first 0.3 s, its start-up lag).
    commanded = math.radians(1.0) * np.sin(2 * math.pi * 0.5 * np.arange(301) * bi.STEP)
    assert np.max(np.abs(deck[:, 0] - commanded)) < 0.1 * math.radians(1.0)


def test_bad_lanes_are_refused_naming_the_parameter():
    with pytest.raises(params.ParameterError, match="command_hold"):
        be.run_experiment_lanes([_lane(CALIBRATED, command_hold=False)], MOTION, 1.0)
    with pytest.raises(params.ParameterError, match="breakaway"):
        be.run_experiment_lanes([_lane(CALIBRATED, breakaway=None)], MOTION, 1.0)
    with pytest.raises(params.ParameterError, match="encoder_resolution"):
        be.run_experiment_lanes([_lane(CALIBRATED, encoder_resolution=None)], MOTION, 1.0)
    with pytest.raises(params.ParameterError, match="tilt_sample_rate"):
        be.run_experiment_lanes([_lane(CALIBRATED, tilt_sample_rate=30.0)], MOTION, 1.0)
    with pytest.raises(params.ParameterError, match="one loop period and one tilt"):
        be.run_experiment_lanes(
            [_lane(CALIBRATED), _lane(CALIBRATED, tilt_sample_rate=100.0)], MOTION, 1.0
        )
    with pytest.raises(params.ParameterError, match="theta0"):
        be.run_experiment_lanes([_lane(CALIBRATED, theta0=0.8)], MOTION, 1.0)
    with pytest.raises(params.ParameterError, match="drive"):
        be.run_experiment_lanes([_lane(CALIBRATED, drive="torque")], MOTION, 1.0)
    with pytest.raises(params.ParameterError, match="horizon"):
        be.run_experiment_lanes([_lane(CALIBRATED)], MOTION, 1.0005)
