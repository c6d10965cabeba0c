"""The stationary start (``lanes.stationary``): a run begun on the linear model's stationary
response to its own sea follows that response from t = 0 (planar and 3-D, uncontrolled and under
the law), and an uncontrolled cell's time-domain variance equals the stationary spectral value
within the sampling error of its seeds, where runs from rest come out biased low."""

import math
from dataclasses import replace
from functools import cache

import numpy as np
import pytest
import yaml

from cranedrake.lanes import crane3d as lanes3d
from cranedrake.lanes import planar, stationary
from cranedrake.lanes.crane3d_inputs import prepare as prepare3d
from cranedrake.lanes.planar_inputs import prepare
from cranedrake.operability.file import parse_study
from cranedrake.params import DelayedFeedback, ParameterError
from cranedrake.params.crane3d import SwingFeedback
from cranedrake.seas import linear
from cranedrake.seas.ship_motion import STARBOARD, calm, crane_motion

H = 0.01


@cache
def studies():
    """The default study's ship and crane, planar and in three dimensions."""
    with open("cranedrake/data/studies/tacs_planar_long_crested.yaml") as f:
        data = yaml.safe_load(f)
    planar_study = parse_study(data)
    data["model"] = "3d"
    return planar_study, parse_study(data)


def _linearization(lane, prep, kind):
    rest = prep([replace(lane, motion=calm(), stationary=False)])
    return stationary.linearize(
        kind._flow(rest), rest["x_init"][0], kind_dofs(kind), kind._lines(rest)
    )


def kind_dofs(kind):
    return (planar._ROLL, planar._HEAVE, planar._SWAY) if kind is planar else lanes3d._MOTION


def _predicted(lin, motion, t, index):
    x = stationary.response(lin, motion, H)
    return (np.exp(1j * np.multiply.outer(t, motion.omega)) @ x[:, index]).real


def _rel_rms(a, b):
    return float(np.sqrt(np.mean((a - b) ** 2)) / np.std(b))


FEEDBACK = DelayedFeedback(0.05, 2.5, H)


@pytest.mark.parametrize("controlled", [False, True])
@pytest.mark.parametrize("heading", [90.0, 135.0])
def test_planar_run_starts_on_its_stationary_response(controlled, heading):
    """Hs 0.1 m (linear regime): the run from the stationary start stays within 2 % (RMS, of
    the swing's standard deviation) of the linear response over its first 200 s; the run from
    rest is off by the whole free oscillation (> 50 %)."""
    st, _ = studies()
    sea = st.grid.sea(0.1, 10.0, math.radians(heading), 0)
    motion = crane_motion(sea, st.rao, st.crane_position, 0.0, st.slew)
    lane = planar.Lane(st.crane, motion, FEEDBACK if controlled else None, stationary=True)
    lin = _linearization(lane, prepare, planar)
    t = np.arange(0.0, 200.0 + 1e-9, 0.1)
    want = _predicted(lin, motion, t, 1)
    still = planar.run_batch([lane], 200.0, sample_period=H, history_every=10).theta[0]
    rest = planar.run_batch([replace(lane, stationary=False)], 200.0, H, 10).theta[0]
    assert _rel_rms(still, want) < 0.02
    assert _rel_rms(rest, want) > 0.2
    if not controlled:  # the fixed boom: the linear model is eq 5.3's, seas.linear's
        assert (
            _rel_rms(want, linear.linear_swing_history(motion, st.crane, t, from_rest=False)) < 1e-6
        )
        assert np.allclose(lin.x_rest[1:4:2], 0.0)


@pytest.mark.parametrize("controlled", [False, True])
def test_3d_run_starts_on_its_stationary_response(controlled):
    """The same for the 3-D crane, both planes, at 135 deg (both swing): its servo-held slew
    gives (uncontrolled) as much tangential tip motion as the ship's yaw, so the linearisation
    is of the lane's own flow, not of a pendulum on a rigid crane."""
    _, st = studies()
    sea = st.grid.sea(0.1, 10.0, math.radians(135), 0)
    motion = crane_motion(sea, st.rao, st.crane_position, 0.0, STARBOARD)
    fb = SwingFeedback(FEEDBACK, FEEDBACK) if controlled else None
    lane = lanes3d.Lane3d(st.crane3d, motion, fb, stationary=True)
    lin = _linearization(lane, prepare3d, lanes3d)
    t = np.arange(0.0, 200.0 + 1e-9, 0.1)
    run = lanes3d.run_batch3d([lane], 200.0, sample_period=H, history_every=10)
    rest = lanes3d.run_batch3d([replace(lane, stationary=False)], 200.0, H, 10)
    for index, got, got_rest in ((2, run.theta[0], rest.theta[0]), (3, run.phi[0], rest.phi[0])):
        want = _predicted(lin, motion, t, index)
        assert _rel_rms(got, want) < 0.03
        assert _rel_rms(got_rest, want) > 0.1


def test_uncontrolled_cell_matches_the_stationary_spectral_value():
    """Beam sea, Tp 12 s, Hs 0.25 m (the linear regime: at 1 m the pendulum's amplitude-
    dependent frequency, a shift w0 theta^2 / 16 of the order of the resonance's width mu,
    moves a realisation's variance by up to 20 %, the nonlinearity the study is for), 600 s
    windows, 24 seeds of 200 components. The sampling
    error of a cell is its seeds' scatter: with a resonance (width mu = 1e-3 rad/s) narrower
    than the components' spacing (4e-3 rad/s), each realisation's variance depends on where
    its random frequencies fall, a standard error of ~15 % of the variance over 24 seeds
    (~40 % over a study's 3), and over a 600 s window the beats of its components near the
    resonance (periods ~1500 s) do not average out either. The stationary runs' mean variance
    is within 3 standard errors of the spectral value; each run's is within 3 % of the linear
    response of its own realisation over the same window (what is left is the nonlinearity);
    from rest (no warm-up) the mean is > 5 standard errors low."""
    st, _ = studies()
    seeds = 24
    heading = math.radians(90)
    hs = 0.25
    sea = st.grid.sea(hs, 12.0, heading, 0)
    spectral = (
        linear.significant_swing_spectral(sea, st.rao, st.crane_position, st.crane, slew=st.slew)
        / 2
    ) ** 2
    motions = [
        crane_motion(st.grid.sea(hs, 12.0, heading, s), st.rao, st.crane_position, 0.0, st.slew)
        for s in range(seeds)
    ]
    t = np.arange(0.0, 600.0 + 1e-9, 0.05)
    own = np.array(
        [np.var(linear.linear_swing_history(m, st.crane, t, from_rest=False)) for m in motions]
    )
    runs = {}
    for still in (True, False):
        lanes = [planar.Lane(st.crane, m, None, stationary=still) for m in motions]
        runs[still] = (planar.run_batch(lanes, 600.0, sample_period=H).significant_theta / 2) ** 2
    var = runs[True]
    se = np.std(var, ddof=1) / math.sqrt(seeds)
    assert abs(var.mean() - spectral) < 3 * se
    print("time-domain / same window linear:", np.round(var / own, 3))
    assert np.max(np.abs(var / own - 1)) < 0.03
    assert (spectral - runs[False].mean()) > 5 * np.std(runs[False], ddof=1) / math.sqrt(seeds)


def test_linearize_refuses_a_state_that_is_not_at_rest():
    st, _ = studies()
    lane = planar.Lane(st.crane, calm(), None)
    rest = prepare([lane])
    x = rest["x_init"][0].copy()
    x[3] = 0.1  # the cable swinging
    with pytest.raises(ParameterError, match="at rest"):
        stationary.linearize(planar._flow(rest), x, kind_dofs(planar), planar._lines(rest))


def test_stationary_lane_refuses_a_released_cable():
    st, _ = studies()
    with pytest.raises(ParameterError, match="theta0"):
        planar.Lane(st.crane, calm(), None, theta0=0.1, stationary=True)
    with pytest.raises(ParameterError, match="theta0"):
        lanes3d.Lane3d(studies()[1].crane3d, calm(), None, phi0=0.1, stationary=True)


def test_a_3d_run_in_a_wind_starts_on_the_mean_wind_s_equilibrium_and_its_gusts():
    """In a steady beam wind on a calm sea the stationary lane starts where the drives hold
    the deflected cargo, and stays there (100 s, to 1e-9 rad), at the force balance
    equilibrium's Newton tolerance) tan theta = k_r U^2 / (m g); in gusts and a small sea (Hs
    0.1 m, 135 deg) it follows the
    linear response about that equilibrium (the gusts' force 2 k U u' and the drag's damping
    linearised at the mean) within 10 % RMS of its swing (measured 7.4 %: the drag's quadratic
    part, u'^2 against 2 U u', with the gusts' intensity near 0.1), which a run from still
    air's rest does not (41 %)."""
    from cranedrake.lanes.stepping import sensed
    from cranedrake.params.wind import Wind, container_drag
    from cranedrake.physics.wind import mean_wind_speed
    from cranedrake.seas.wind import wind_components

    _, st = studies()
    crane = replace(st.crane3d, drag=container_drag())
    fb = SwingFeedback(FEEDBACK, FEEDBACK)
    steady = wind_components(Wind(12.0, heading=math.radians(270), spectrum="steady"))
    lane = lanes3d.Lane3d(crane, calm(), fb, stationary=True, wind=steady)
    run = lanes3d.run_batch3d([lane], 100.0, sample_period=H, history_every=10)
    theta = run.theta[0]
    u = mean_wind_speed(12.0, 25.0)
    weight = crane.crane.cargo.mass * crane.crane.cargo.gravity
    assert theta[0] == pytest.approx(-math.atan(crane.drag.coefficients[0] * u * u / weight),
                                     rel=1e-7)  # fmt: skip
    assert np.max(np.abs(theta - theta[0])) < 1e-9
    assert np.max(np.abs(run.phi[0])) < 1e-9
    # gusts and a small sea, about the same mean
    sea = st.grid.sea(0.1, 10.0, math.radians(135), 0)
    motion = crane_motion(sea, st.rao, st.crane_position, 0.0, STARBOARD)
    gusty = wind_components(Wind(12.0, heading=math.radians(270), components=40, seed=3))
    lane = lanes3d.Lane3d(crane, motion, fb, stationary=True, wind=gusty)
    mean, gusts = stationary._windy(lane)
    assert np.allclose(mean, steady.c[:, 0].real)
    rows = lanes3d.FLOW_ROWS_WIND
    lin = stationary.lane_linearization(lane, prepare3d, lanes3d._flow, rows, lanes3d._lines,
                                        tuple(mean))  # fmt: skip
    both = stationary._with_gusts(sensed(lane), gusts)
    t = np.arange(0.0, 200.0 + 1e-9, 0.1)
    run = lanes3d.run_batch3d([lane], 200.0, sample_period=H, history_every=10)
    rest = lanes3d.run_batch3d([replace(lane, stationary=False)], 200.0, H, 10)
    want = lin.x_rest[2] + _predicted(lin, both, t, 2)
    assert _rel_rms(run.theta[0], want) < 0.1
    assert _rel_rms(rest.theta[0], want) > 0.3
