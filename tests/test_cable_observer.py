"""The cable-angle observer (``systems.cable_observer``): its discretisation and gains against
independent computations, its estimate on the linear model it assumes, the Drake system, the
experiment's lanes with it against the diagram, what it buys on the calibrated scale model,
and its bad inputs."""

import math
from dataclasses import replace

import numpy as np
import pytest
import scipy.linalg
from pydrake.systems.analysis import DiscreteTimeApproximation
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, LinearSystem

from cranedrake import params
from cranedrake.builders import build_scale_experiment
from cranedrake.calibration.experiment import CALIBRATED, Case, outcomes
from cranedrake.lanes import experiment as be
from cranedrake.lanes import experiment_inputs as bi
from cranedrake.params import ParameterError
from cranedrake.physics.kinematics import tip_motion
from cranedrake.systems import cable_observer as co

SPEC = params.SCALE_OBSERVER
CRANE = CALIBRATED.crane()
SENSORS = CALIBRATED.sensors()
MOTION = params.scale_model_resonant_motion()


@pytest.fixture(scope="module")
def design():
    return co.experiment_observer(CRANE, SPEC, SENSORS)


def test_the_levers_are_the_tip_s_derivatives_by_finite_differences():
    b, beta0, e = CRANE.boom, CRANE.boom.luff_angle, 1e-6
    still = (0.0, 0.0, 0.0)

    def x(alpha, beta):
        return tip_motion(
            (alpha, 0, 0), still, (beta, 0, 0), b.pivot_distance, b.pivot_angle, b.length
        )[0]

    t_a, t_b = co.tip_levers(CRANE, beta0)
    assert t_a == pytest.approx((x(e, beta0) - x(-e, beta0)) / (2 * e), rel=1e-8)
    assert t_b == pytest.approx((x(0, beta0 + e) - x(0, beta0 - e)) / (2 * e), rel=1e-8)
    # the roll lever is minus the tip's height above the roll centre (eq 5.12 linearised)
    assert t_a == pytest.approx(-b.nominal_tip_height, rel=1e-9)


def test_the_discretisation_is_drake_s_and_the_noise_integral(design):
    """A_d against Drake's ``DiscreteTimeApproximation``; W_d against the integral of
    e^{As} G Q G' e^{A's} by the trapezoid rule on 4001 points."""
    d = design
    sys = LinearSystem(d.a, d.g, np.eye(7), np.zeros((7, 3)))
    approx = DiscreteTimeApproximation(sys, d.period)
    np.testing.assert_allclose(d.ad, approx.A(), rtol=0, atol=1e-12)
    s = np.linspace(0.0, d.period, 4001)
    gqg = d.g @ d.q @ d.g.T
    vals = np.array([scipy.linalg.expm(d.a * si) @ gqg @ scipy.linalg.expm(d.a * si).T for si in s])
    np.testing.assert_allclose(d.wd, np.trapezoid(vals, s, axis=0), rtol=1e-6, atol=1e-15)


def test_a_single_rate_gain_is_the_riccati_solution_and_the_periodic_recursion(design):
    """m = 1: Drake's gain equals K = P C' (C P C' + V)^-1 with P from scipy's discrete
    Riccati solver written here, and the periodic recursion run with one phase."""
    d = design
    p = scipy.linalg.solve_discrete_are(d.ad.T, d.c.T, d.wd, d.v)
    k = p @ d.c.T @ np.linalg.inv(d.c @ p @ d.c.T + d.v)
    drake = co.periodic_gains(d.ad, d.wd, d.c, d.v, 1)[0]
    np.testing.assert_allclose(drake, k, rtol=1e-6, atol=1e-9)
    recursion = co.riccati_cycle(d.ad, d.wd, d.c, d.v, 1)[0][0]
    np.testing.assert_allclose(recursion, k, rtol=1e-6, atol=1e-9)


def test_the_periodic_gains_give_the_error_they_predict_on_their_own_model(design):
    """Monte Carlo on the linear model the filter assumes (its W_d, V, the tilt read every
    m-th loop): the estimate's error variance of theta and alpha at each phase against the
    recursion's posterior covariance, within the sampling error of 40 000 loops."""
    d = design
    rng = np.random.default_rng(1)
    n_loops = 40_000
    chol_w = np.linalg.cholesky(d.wd + 1e-30 * np.eye(7))
    x = np.zeros(7)
    z = np.zeros(7)
    prior, out = np.empty(7), np.empty(7)
    errors = [[] for _ in range(d.m)]
    since = d.m - 1.0
    for k in range(n_loops):
        x = d.ad @ x + chol_w @ rng.standard_normal(7)
        y = d.c @ x + d.c0 + np.sqrt(np.diag(d.v)) * rng.standard_normal(3)
        since = co.observer_phase(k % d.m == 0, since, d.m)
        co.observer_update(z, y, d.gains[int(since)], d.ad, d.c, d.c0, prior, out)
        z = out.copy()
        if k > 2000:
            errors[int(since)].append(d.e @ (z - x))
    posterior = co.posterior_covariances(d)
    for phase in (0, d.m // 2, d.m - 1):
        err = np.array(errors[phase])
        predicted = np.diag(d.e @ posterior[phase] @ d.e.T)
        measured = err.var(axis=0)
        # var of a variance estimate: 2 sigma^4 / N (N ~ 3800 per phase): 2.3 % sd
        np.testing.assert_allclose(measured[[0, 2]], predicted[[0, 2]], rtol=0.12)


def test_the_observer_system_converts_and_equals_the_update():
    d = co.experiment_observer(CRANE, SPEC, SENSORS)
    obs = co.CableAngleObserver(d)
    assert obs.ToAutoDiffXd() is not None
    builder = DiagramBuilder()
    o = builder.AddSystem(obs)
    y = np.array([CRANE.boom.luff_angle + 0.01, -CRANE.boom.luff_angle + 0.02, 0.003])
    for port, value in zip((o.boom_input, o.cable_input, o.roll_input), y, strict=True):
        src = builder.AddSystem(ConstantVectorSource([value, 0.0, 0.0]))
        builder.Connect(src.get_output_port(), port)
    count = builder.AddSystem(ConstantVectorSource([1.0]))
    builder.Connect(count.get_output_port(), o.readings_input)
    diagram = builder.Build()
    ctx = diagram.CreateDefaultContext()
    octx = o.GetMyMutableContextFromRoot(ctx)
    o.set_initial(octx, 0.0)
    z0 = d.initial_state(0.0)
    prior, out = np.empty(7), np.empty(7)
    co.observer_update(z0, y, d.gains[0], d.ad, d.c, d.c0, prior, out)  # a new reading
    est = co.observer_estimate(out, d.e)
    np.testing.assert_allclose(o.cable_output.Eval(octx), [est[0], est[1], 0.0], atol=1e-15)
    np.testing.assert_allclose(o.roll_output.Eval(octx), [est[2], est[3], 0.0], atol=1e-15)


@pytest.mark.parametrize("drive, theta0", [("pid", 0.0), ("computed_torque", 0.05)])
def test_lanes_with_the_observer_are_the_diagram_bit_for_bit(drive, theta0):
    """The interpreted lanes with the observer give the diagram's theta and beta to the last
    bit over 2.5 s on the calibrated sensors (measured: 0.0), from rest and from a swing."""
    u = CALIBRATED
    lane = bi.ExperimentLane(
        u.crane(), u.sensors(), u.servo(), params.SCALE_CONTROL, drive, theta0, SPEC
    )
    got = be.run_experiment_lanes([lane], MOTION, 2.5, history_every=1, compiled=False)
    run = build_scale_experiment(
        lane.crane, MOTION, lane.feedback, lane.sensors, lane.servo, drive=drive, observer=SPEC
    ).simulate(2.5, theta0=theta0)
    np.testing.assert_allclose(got.theta[0], run.theta, rtol=0, atol=1e-15)
    np.testing.assert_allclose(got.beta[0], run.beta, rtol=0, atol=1e-15)


@pytest.mark.slow  # the default suite checks it on seeds 0-7 through reproduce's control.*
def test_the_observer_at_least_halves_the_calibrated_peak():
    """The issue's goal on the calibrated scale sensors (tilt lag 0.3 s, noise 0.1 deg),
    Fig 6.6's 30 s, on seeds the presets were not chosen on (8-11): the raw rebuild peaks
    near the calibration's 0.080 rad, the observer at most half of it (measured 0.075 and
    0.025 rad over seeds 8-15). A wrong lever, gain or timing loses it."""
    raw, observed = outcomes(
        [Case(CALIBRATED), Case(CALIBRATED, observer=SPEC)], seeds=4, first_seed=8
    )
    assert 0.06 < raw["peak_rad"] < 0.10
    assert observed["peak_rad"] <= 0.5 * raw["peak_rad"]


def test_bad_observers_are_refused():
    with pytest.raises(ParameterError, match="observer.roll_frequency"):
        params.CableObserver(roll_frequency=0.0, roll_rms=0.01)
    with pytest.raises(ParameterError, match="observer.roll_rms"):
        params.CableObserver(roll_frequency=1.0, roll_rms=-0.01)
    with pytest.raises(ParameterError, match="observer.roll_damping"):
        params.CableObserver(roll_frequency=1.0, roll_rms=0.01, roll_damping=0.0)
    with pytest.raises(ParameterError, match="observer.cargo_accel_psd"):
        params.CableObserver(roll_frequency=1.0, roll_rms=0.01, cargo_accel_psd=math.nan)
    with pytest.raises(ParameterError, match="roll sensor's period"):
        co.design_observer(CRANE, SPEC, 0.005, 1e-3, 0.3, 1e-3, 0.0123)
    with pytest.raises(ValueError, match="observer feeds the delayed-feedback law"):
        build_scale_experiment(CRANE, MOTION, None, SENSORS, CALIBRATED.servo(), observer=SPEC)
    with pytest.raises(ParameterError, match="observer.roll_rms"):
        replace(SPEC, roll_rms=math.radians(50))
