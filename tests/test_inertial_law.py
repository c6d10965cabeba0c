"""The law in inertial coordinates with the ship's measured motion (eqs 5.12-5.14 with sway and the
cancellation weight w) and the motion reference unit that measures it (``params.mru``,
``systems.MotionReferenceUnit``): each against an independent computation."""

import dataclasses
import math

import numpy as np
import pytest
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator
from pydrake.systems.framework import DiagramBuilder

from cranedrake import params, seas
from cranedrake.builders import BoomDrive, build_crane_diagram
from cranedrake.builders.crane3d import build_crane3d_diagram
from cranedrake.builders.parts import (
    AddMotionReferenceUnit,
    AddShipMotion,
    simulator_config,
    start_mru,
)
from cranedrake.lanes.crane3d import STATISTICS as STATISTICS3D
from cranedrake.lanes.crane3d import run_batch3d
from cranedrake.lanes.crane3d_inputs import _MOTION, Lane3d
from cranedrake.lanes.planar import HAVE_NUMBA, run_batch
from cranedrake.lanes.planar_inputs import Lane
from cranedrake.params.mru import (
    ANGLE,
    TRANSLATION,
    Mru,
    mru_transfer,
    reading_noise,
)
from cranedrake.physics import frames3d as f3
from cranedrake.physics import kinematics3d as k3
from cranedrake.physics.kinematics import STILL, feedback_boom_reference, tip_motion
from cranedrake.seas.ship_motion import motion_at_point, planar_crane_motion, realise
from cranedrake.systems import MotionReferenceUnit, PriorityRateLimiter, priority_rates

_BASE = params.tacs1()
CRANE = params.design_crane(
    _BASE.boom,
    params.Cargo(_BASE.cargo.cable_length, params.REAL_SEA_CARGO_DAMPING, _BASE.cargo.mass),
)
H = 0.01


def _sea_motion(seed=4, hs=1.5, heading_deg=90.0, components=60):
    sea = seas.SeaState(
        hs=hs, tp=9.0, heading=math.radians(heading_deg), seed=seed, components=components
    )
    return seas.ship_motion.crane_motion(sea, seas.rao.tacs1_proxy(), params.TACS_CRANE2_POSITION)


def _tip_and_target(handles, times):
    """The tip's inertial x, the ship's sway and the law's target x_0 + k l sin(theta(t - tau))
    (from the delay line's output), at ``times``, from one run of ``handles``' diagram."""
    context = handles.initial_context(0.02)
    sim = Simulator(handles.diagram, context)
    ApplySimulatorConfig(handles.default_config(), sim)
    sim.Initialize()
    kl = handles.feedback.gain * handles.crane.cargo.cable_length
    x0 = handles.crane.boom.nominal_tip_x
    rows = []

    def ev(port):
        return port.Eval(port.get_system().GetMyContextFromRoot(context))

    for t in times:
        sim.AdvanceTo(t)
        tip, sway = ev(handles.tip_port), ev(handles.ship.sway_output)
        delayed, beta = ev(handles.delay.get_output_port()), ev(handles.boom_reference)
        rows.append((tip[0], sway[0], x0 + kl * math.sin(delayed[0]), beta[0]))
    rows = np.array(rows)
    assert np.all(np.isfinite(rows))
    return rows


def test_full_cancellation_puts_the_tip_on_the_feedback_alone_in_an_irregular_sea():
    """w = 1, roll and sway measured exactly, the boom ideal: the tip's inertial x equals
    x_0 + k l sin(theta(t - tau)) in a beam sea with sway, to round-off, while the thesis's
    law (roll alone) leaves the sway on the tip exactly."""
    motion = _sea_motion()
    times = np.linspace(5.0, 60.0, 12)
    inertial = params.DelayedFeedback(0.1, 2.5, H, cancellation=1.0, cancel_translation=True)
    rows = _tip_and_target(
        build_crane_diagram(CRANE, motion, inertial, BoomDrive.IDEAL, compiled=False), times
    )
    assert np.ptp(rows[:, 1]) > 0.2  # the ship sways by decimetres
    np.testing.assert_allclose(rows[:, 0], rows[:, 2], rtol=0, atol=1e-11)
    thesis = params.DelayedFeedback(0.1, 2.5, H)
    rows = _tip_and_target(build_crane_diagram(CRANE, motion, thesis, BoomDrive.IDEAL), times)
    np.testing.assert_allclose(rows[:, 0] - rows[:, 1], rows[:, 2], rtol=0, atol=1e-11)


def test_no_cancellation_is_the_feedback_in_the_ship_s_coordinates():
    """w = 0: the boom angle is eq 5.13 on a level ship, so the tip's position in the deck's
    axes (d cos phi + L cos beta from the pivot's foot) is the target."""
    motion = _sea_motion()
    law = params.DelayedFeedback(0.1, 2.5, H, cancellation=0.0, cancel_translation=True)
    rows = _tip_and_target(
        build_crane_diagram(CRANE, motion, law, BoomDrive.IDEAL), np.linspace(5, 40, 8)
    )
    b = CRANE.boom
    deck_x = b.pivot_distance * np.cos(b.pivot_angle) + b.length * np.cos(rows[:, 3])
    np.testing.assert_allclose(deck_x, rows[:, 2], rtol=0, atol=1e-11)


def test_the_weight_blends_linearly_to_first_order():
    """Eq 5.13 with w: x_P - x_0 = k l theta_d + (1 - w)(s - H alpha) to first order (the
    derivation in ``feedback_boom_reference``), checked by finite amplitudes."""
    b = CRANE.boom
    kl = 0.1 * CRANE.cargo.cable_length
    height = b.nominal_tip_height
    for w in (0.0, 0.3, 1.0):
        eps = 1e-5
        roll, sway, theta = (2 * eps, 0.0, 0.0), (-3 * eps, 0.0, 0.0), (eps, 0.0, 0.0)
        beta = feedback_boom_reference(
            theta,
            roll,
            b.nominal_tip_x,
            kl,
            b.pivot_distance,
            b.pivot_angle,
            b.length,
            sway,
            w,
            cancel_translation=True,
        )
        tip = tip_motion(roll, STILL, beta, b.pivot_distance, b.pivot_angle, b.length, sway)
        predicted = kl * eps + (1 - w) * (sway[0] - height * roll[0])
        assert tip[0] - b.nominal_tip_x == pytest.approx(predicted, rel=1e-4, abs=1e-12)


def test_bad_weights_are_refused():
    for w in (-0.1, 1.2, float("nan")):
        with pytest.raises(params.ParameterError, match="cancellation"):
            params.DelayedFeedback(0.1, 2.5, cancellation=w)
    with pytest.raises(params.ParameterError, match="cancel_translation"):
        params.DelayedFeedback(0.1, 2.5, cancel_translation="yes")


# -- the motion reference unit -----------------------------------------------------------------


def _analytic(omega, kind, mru):
    """The MRU's transfer written out: 1 / (1 + s / w_b) for an angle, s^2 / (s^2 + 2 zeta w_c s
    + w_c^2) / (1 + s / w_b) for a translation, times the hold's e^(-s h / 2)."""
    s = 1j * np.asarray(omega)
    wb = 2 * math.pi * mru.bandwidth
    lag = 1 / (1 + s / wb)
    if kind == TRANSLATION:
        wc = 2 * math.pi / mru.highpass_period
        lag = lag * s * s / (s * s + 2 * mru.highpass_damping * wc * s + wc * wc)
    return lag * np.exp(-s * mru.output_period / 2)


def test_the_mru_transfer_is_its_filters_analytic_response():
    mru = Mru(bandwidth=2.0, highpass_period=40.0, highpass_damping=0.6)
    omega = np.linspace(-3.0, 3.0, 41)
    for kind in (ANGLE, TRANSLATION):
        np.testing.assert_allclose(
            mru_transfer(omega, kind, mru), _analytic(omega, kind, mru), rtol=1e-12, atol=1e-15
        )
    # The high-pass loses the slow motion: a 300 s swell is measured at a tenth or less.
    assert abs(mru_transfer(2 * math.pi / 300, TRANSLATION, Mru(highpass_period=25.0))) < 0.01


def test_the_mru_system_measures_a_sinusoid_as_its_transfer_says():
    """The Drake system (filters integrated, readings sampled and held, no noise) driven by a
    sway sinusoid from its stationary start: each reading equals Re(M(i w) A e^(i w t_k)) of
    the transfer without the hold, to the integrator's accuracy."""
    mru = Mru(bandwidth=5.0, highpass_period=30.0, translation_noise=0.0, angle_noise=0.0)
    w, amp = 0.7, 0.4
    motion = seas.MotionComponents(
        c=np.array([[0], [amp], [0], [0.01j], [0], [0]], dtype=complex), omega=np.array([w])
    )
    builder = DiagramBuilder()
    ship = AddShipMotion(builder, motion)
    unit, measured = AddMotionReferenceUnit(builder, mru, ship, ("roll", "sway"))
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    start_mru(context, unit, motion)
    sim = Simulator(diagram, context)
    sim.get_mutable_integrator().set_target_accuracy(1e-10)
    sim.Initialize()
    m_sway = mru_transfer(w, TRANSLATION, mru, hold=False)
    m_roll = mru_transfer(w, ANGLE, mru, hold=False)
    for t in (3.003, 10.005, 27.507):  # between readings (one at t itself is not yet taken)
        sim.AdvanceTo(t)
        t_k = math.floor(t / mru.output_period + 1e-9) * mru.output_period
        own = unit.GetMyContextFromRoot(context)
        sway, roll = measured["sway"].Eval(own), measured["roll"].Eval(own)
        e = np.exp(1j * w * t_k)
        assert sway[0] == pytest.approx((m_sway * amp * e).real, abs=2e-7)
        assert sway[1] == pytest.approx((1j * w * m_sway * amp * e).real, abs=2e-7)
        assert roll[0] == pytest.approx((m_roll * 0.01j * e).real, abs=1e-9)


def test_the_mru_noise_is_unit_gaussian_and_repeats():
    with np.errstate(over="ignore"):
        draws = np.array([reading_noise(7, k, 3) for k in range(20000)])
        again = np.array([reading_noise(7, k, 3) for k in range(5)])
        other = np.array([reading_noise(7, k, 1) for k in range(20000)])
    assert abs(draws.mean()) < 4 / math.sqrt(draws.size)
    assert draws.std() == pytest.approx(1.0, abs=0.02)
    assert abs(np.corrcoef(draws[1:], draws[:-1])[0, 1]) < 0.03
    assert abs(np.corrcoef(draws, other)[0, 1]) < 0.03
    np.testing.assert_array_equal(again, draws[:5])


def test_the_mru_converts_to_autodiff():
    unit = MotionReferenceUnit(Mru(), ("roll", "heave", "sway"))
    ad = unit.ToAutoDiffXd()
    assert ad.num_continuous_states() == unit.num_continuous_states() == 7
    assert ad.num_output_ports() == 3


def test_bad_mru_values_are_refused():
    for kwargs, name in (
        ({"output_rate": 0.0}, "output_rate"),
        ({"bandwidth": -1.0}, "bandwidth"),
        ({"bandwidth": 500.0}, "bandwidth"),
        ({"highpass_period": 0.1}, "highpass_period"),
        ({"angle_noise": -0.1}, "angle_noise"),
        ({"translation_noise": float("nan")}, "translation_noise"),
        ({"seed": -1}, "seed"),
    ):
        with pytest.raises(params.ParameterError, match=name):
            Mru(**kwargs)
    crane = params.tacs1()
    law = params.DelayedFeedback(0.05, 2.5, H, cancel_translation=True)
    with pytest.raises(params.ParameterError, match="whole number"):
        run_batch([Lane(crane, _sea_motion(), law, mru=Mru(output_rate=30.0))], 10.0)


# -- the lanes against the diagram ----------------------------------------------------------------


@pytest.mark.skipif(not HAVE_NUMBA, reason="numba is not installed")
def test_lanes_with_the_inertial_law_and_an_mru_match_the_diagram():
    """The batch lanes (the MRU's stationary filter output read every output period, with the
    Drake system's noise draws, held) against the diagram (the MRU's filters integrated by RK3
    at h): every new law and sensor combination over 120 s of a beam sea."""
    motion = _sea_motion(seed=9, hs=2.0)
    mru = Mru(bandwidth=2.0, highpass_period=60.0, seed=3)
    cases = [
        (params.DelayedFeedback(0.1, 2.5, H, cancel_translation=True), None),
        (params.DelayedFeedback(0.1, 2.5, H, cancellation=0.6, cancel_translation=True), mru),
        (params.DelayedFeedback(0.1, 2.5, H), mru),
        (params.DelayedFeedback(0.1, 2.5, H, cancellation=0.0), None),
    ]
    lanes = [Lane(CRANE, motion, fb, theta0=0.01, mru=m) for fb, m in cases]
    result = run_batch(lanes, 120.0, history_every=10)
    config = simulator_config("runge_kutta3", H, None)
    for i, (fb, m) in enumerate(cases):
        handles = build_crane_diagram(CRANE, motion, fb, BoomDrive.PID, log_period=10 * H, mru=m)
        theta = handles.simulate(120.0, theta0=0.01, config=config).theta
        assert np.max(np.abs(theta)) > 1e-3
        assert np.max(np.abs(result.theta[i] - theta)) < 2e-7, (i, fb, m)  # measured 4e-8


# -- the slewing crane ---------------------------------------------------------------------------


def _oblique_motion(seed=2, hs=1.5, components=40):
    sea = seas.SeaState(hs=hs, tp=9.0, heading=math.radians(120), components=components, seed=seed)
    return planar_crane_motion(
        motion_at_point(realise(sea), seas.tacs1_proxy(), (params.TACS_CRANE2_POSITION[0], 0, 0))
    )


def test_full_cancellation_in_3d_puts_the_tip_on_the_feedback_alone():
    """w = 1, the six motions measured exactly, the translation cancelled: at every instant of
    an oblique irregular sea the slew and luff references put the tip (on the true ship) at
    the pivot's fixed vertical plus the feedback's radial and tangential targets, to
    round-off; the thesis's law (no translation) leaves the station's sway and surge on it."""
    crane = params.tacs1_3d(slew_angle=0.4)
    b, l = crane.crane.boom, crane.crane.cargo.cable_length
    motion = _oblique_motion()
    ev = motion.evaluate(np.linspace(3.0, 90.0, 15))
    delayed_in, delayed_out = (0.03, 0.01, -0.002), (-0.02, 0.004, 0.001)
    slew_c, luff_c = (crane.slew_angle, 0.0, 0.0), (b.luff_angle, 0.0, 0.0)
    for inertial in (True, False):
        for n in range(ev.shape[2]):
            m = [tuple(ev[d, :, n]) for d in _MOTION]
            ship = k3.law_ship(m, 1.0)
            sigma, beta, miss = k3.swing_references(
                ship,
                l,
                slew_c,
                luff_c,
                delayed_in,
                delayed_out,
                0.1,
                0.08,
                True,
                True,
                b.pivot_distance,
                b.pivot_angle,
                b.length,
                inertial,
            )
            assert miss < 1e-9
            pivot = f3.ship_point(ship, k3.pivot_offset(b.pivot_distance, b.pivot_angle))
            tip = k3.boom_point(k3.boom_frame(ship, sigma[:2], beta[:2]), pivot, b.length)[0]
            rho, tan = k3.swing_targets(
                delayed_in, delayed_out, luff_c, 0.1 * l, 0.08 * l, b.length
            )
            c, s = math.cos(slew_c[0]), math.sin(slew_c[0])
            x = b.pivot_distance * math.cos(b.pivot_angle) + c * rho[0] + s * tan[0]
            z = -s * rho[0] + c * tan[0]
            if not inertial:  # the centre is carried by the station's translation
                x, z = x + ship.r[0], z + ship.r[2]
            assert tip[0] == pytest.approx(x, abs=1e-9)
            assert tip[2] == pytest.approx(z, abs=1e-9)


def test_the_3d_law_and_the_mru_convert_to_autodiff_in_the_diagram():
    crane = params.tacs1_3d(slew_angle=0.4)
    law = params.DelayedFeedback(0.1, 2.5, 0.05, cancellation=0.7, cancel_translation=True)
    d = build_crane3d_diagram(
        crane, _oblique_motion(), params.SwingFeedback(law, law), mru=Mru(output_rate=20.0)
    )
    assert d.mru is not None
    d.diagram.ToAutoDiffXd()


@pytest.mark.skipif(not HAVE_NUMBA, reason="numba is not installed")
def test_3d_lanes_with_the_inertial_law_and_an_mru_match_the_diagram():
    """Both laws with w < 1, the translation cancelled and the MRU (its noise included), and
    the thesis's laws read through the MRU: the 3-D lanes equal the 3-D diagram over 120 s."""
    h = 0.05
    crane = params.tacs1_3d(slew_angle=0.4)
    tau = round(0.25 * crane.crane.cargo.period / h) * h
    # (a slow filter: the diagram integrates it by RK3 at h, the lanes have it exactly)
    mru = Mru(output_rate=20.0, bandwidth=0.5, highpass_period=60.0, seed=5)
    cases = [
        (params.DelayedFeedback(0.1, tau, h, cancellation=0.7, cancel_translation=True), mru),
        (params.DelayedFeedback(0.1, tau, h), mru),
        (params.DelayedFeedback(0.1, tau, h, cancel_translation=True), None),
    ]
    motion = _oblique_motion()
    lanes = [
        Lane3d(crane, motion, params.SwingFeedback(fb, fb), theta0=0.02, phi0=-0.01, mru=m)
        for fb, m in cases
    ]
    batch = run_batch3d(lanes, 120.0, sample_period=h, history_every=1)
    for i, lane in enumerate(lanes):
        run = build_crane3d_diagram(
            crane, motion, lane.feedback, log_period=h, mru=lane.mru
        ).simulate(120.0, theta0=0.02, phi0=-0.01, config=simulator_config("runge_kutta3", h, None))
        assert np.max(np.abs(run.theta)) > 1e-3
        assert np.max(np.abs(batch.theta[i] - run.theta)) < 1e-6, i
        assert np.max(np.abs(batch.phi[i] - run.phi)) < 1e-6, i
        assert np.max(np.abs(batch.beta[i] - run.beta)) < 1e-6, i


@pytest.mark.parametrize(
    "mru",
    [Mru(), Mru(noise_correlation_time=0.0, translation_noise=0.002)],
    ids=["wandering", "white"],
)
def test_the_linear_sensor_error_swing_matches_the_lanes_in_a_calm_sea(mru):
    """No sea, only the MRU's errors: the lanes' significant swing (eight noise seeds, 2400 s
    after a 600 s settling) equals ``linear.sensor_error_significant`` (the errors' spectrum
    through the boom's servo and the closed loop) within four standard errors of the seeds'
    mean, for an error that wanders over 10 s and for a white one (which the servo filters)."""
    fb = params.DelayedFeedback(0.05, 2.5, H, cancel_translation=True)
    lanes = [
        Lane(CRANE, seas.ship_motion.calm(), fb, mru=dataclasses.replace(mru, seed=s))
        for s in range(8)
    ]
    swing = run_batch(lanes, 3000.0, statistics_from=600.0).significant_theta
    predicted = seas.linear.sensor_error_significant(CRANE, fb, mru)
    assert predicted > 0
    assert abs(swing.mean() - predicted) < 4 * swing.std(ddof=1) / math.sqrt(swing.size)
    assert seas.linear.sensor_error_significant(CRANE, fb, None) == 0.0


# -- the saturation-aware law ----------------------------------------------------------------------


def test_priority_rates_keep_the_limit_and_give_the_feedback_priority():
    rng = np.random.default_rng(3)
    for d_f, d_c in rng.normal(0.0, 0.08, size=(2000, 2)):
        v_f, v_c = priority_rates(d_f, d_c, 0.05)
        assert abs(v_f + v_c) <= 0.05 + 1e-15 and abs(v_f) + abs(v_c) <= 0.05 + 1e-15
        assert v_f == (d_f if abs(d_f) <= 0.05 else math.copysign(0.05, d_f))
        if abs(d_f) + abs(d_c) <= 0.05:  # below the limit both parts are followed
            assert (v_f, v_c) == (d_f, d_c)
        if abs(d_f) >= 0.05:  # the feedback takes it all: no cancellation
            assert v_c == 0.0
    assert PriorityRateLimiter(0.05, 1.0).ToAutoDiffXd().num_continuous_states() == 2


def _rough_3d(aware: bool):
    crane = params.tacs1_3d(slew_angle=0.4)
    tau = round(0.25 * crane.crane.cargo.period / 0.05) * 0.05
    law = params.DelayedFeedback(0.1, tau, 0.05, cancel_translation=True)
    return crane, params.SwingFeedback(law, law, saturation_aware=aware)


def test_the_saturation_aware_law_never_commands_past_the_limit():
    """Hs 3 m oblique: the whole law asks for more luff rate than the drive has (its plain
    limiter saturates for a minute of 100 s); the saturation-aware limiter's command stays
    within the limit at every logged instant, and its feedback's own demand never passes it."""
    crane, aware = _rough_3d(True)
    _, plain = _rough_3d(False)
    motion = _oblique_motion(hs=3.0)
    limit = crane.limits.luff_rate
    run = build_crane3d_diagram(crane, motion, plain).simulate(100.0)
    assert run.events["luff_rate_saturated_s"] > 10.0
    run = build_crane3d_diagram(crane, motion, aware, log_period=0.05).simulate(100.0)
    assert run.events["luff_rate_saturated_s"] == 0.0
    commanded = run["luff_command_rate"]
    assert np.max(np.abs(commanded)) <= limit * (1 + 1e-12)
    assert np.max(np.abs(commanded)) > 0.9 * limit  # it does reach the limit


@pytest.mark.skipif(not HAVE_NUMBA, reason="numba is not installed")
def test_3d_lanes_with_the_saturation_aware_law_match_the_diagram():
    crane, aware = _rough_3d(True)
    motion = _oblique_motion(hs=3.0)
    lane = Lane3d(crane, motion, aware, theta0=0.02, mru=Mru(output_rate=20.0, bandwidth=0.5))
    batch = run_batch3d([lane], 100.0, sample_period=0.05, history_every=1)
    run = build_crane3d_diagram(crane, motion, aware, log_period=0.05, mru=lane.mru).simulate(
        100.0, theta0=0.02, config=simulator_config("runge_kutta3", 0.05, None)
    )
    assert np.max(np.abs(batch.theta[0] - run.theta)) < 1e-6
    assert np.max(np.abs(batch.beta[0] - run.beta)) < 1e-6
    assert batch.stats[0, STATISTICS3D.index("luff_rate_saturated_s")] == pytest.approx(
        run.events["luff_rate_saturated_s"], abs=0.051
    )
    # the command reaches its limit and never passes it, in the lanes as in the diagram
    over = batch.stats[0, STATISTICS3D.index("peak_command_rate_over_limit")]
    assert over == pytest.approx(run.events["peak_command_rate_over_limit"], abs=1e-6)
    assert 0.9 < over <= 1.0 + 1e-12


# -- in the operability study ----------------------------------------------------------------------


_STUDY = {
    "name": "inertial_small",
    "crane": {"preset": "tacs1", "damping_per_s": 0.001},
    "grid": {
        "hs_step_m": 0.5,
        "hs_max_m": 1.0,
        "tp_s": {"from_s": 7.5, "to_s": 10, "step_s": 2.5},
        "headings_deg": [90],
        "components": 60,
    },
    "duration_s": 120,
    "seeds": 2,
    "sample_period_s": 0.05,
    "controllers": [
        {"name": "thesis", "type": "delayed_feedback", "gain": 0.05, "delay_s": 2.5},
        {
            "name": "inertial",
            "type": "delayed_feedback",
            "gain": 0.05,
            "delay_s": 2.5,
            "cancellation": 0.5,
            "cancel_translation": True,
        },
        {"name": "designed", "type": "designed"},
    ],
    "design": {
        "gains": [0.1, 0.2],
        "delay_fractions": [0.2, 0.3],
        "cancellations": [0.0, 0.5, 1.0],
        "cancel_translation": True,
    },
    "sensors": {"mru": {"output_rate_hz": 20}},
    "criteria": {"significant_swing_deg": [2, 5], "luff_rate_rad_s": 0.05},
}


def _small_study(**changes):
    from cranedrake.operability.file import parse_study

    data = {**_STUDY, **changes}
    return parse_study(data, "")


def test_the_study_reads_the_laws_keys_and_its_mru():
    st = _small_study()
    assert st.mru == Mru(output_rate=20.0)
    inertial = st.controllers[1]
    assert (inertial.cancellation, inertial.cancel_translation) == (0.5, True)
    assert st.design.cancellations == (0.0, 0.5, 1.0) and st.design.cancel_translation
    from cranedrake.operability.design import design_gains, feedback_table

    schedule = design_gains(st)
    assert set(np.unique(schedule.cancellation)) <= {0.0, 0.5, 1.0}
    table = feedback_table(st, schedule)
    assert table[1][0][0].cancellation == 0.5 and table[1][0][0].cancel_translation
    designed = table[2][0][0]
    assert designed.cancel_translation and designed.cancellation == schedule.cancellation[0, 0]
    from cranedrake.operability.lanes import OperabilityLanes

    index = int(np.ravel_multi_index((1, 0, 0, 0, 0), st.shape))
    lane = OperabilityLanes(st, table).lanes(index, index + 1)[0]
    assert lane.mru == st.mru and lane.feedback.cancellation == 0.5


def test_bad_study_keys_for_the_laws_are_refused():
    from cranedrake.operability.file import StudyFileError

    bad = dict(_STUDY["controllers"][1], cancellation=2.0)
    with pytest.raises(StudyFileError, match="cancellation"):
        _small_study(controllers=[bad])
    with pytest.raises(StudyFileError, match="output_rate"):
        _small_study(sensors={"mru": {"output_rate_hz": 30}})  # not a whole number of 0.05 s
    with pytest.raises(StudyFileError, match="saturation_aware"):
        _small_study(controllers=[dict(_STUDY["controllers"][0], saturation_aware=True)])
    with pytest.raises(StudyFileError, match="cancellations"):
        _small_study(design=dict(_STUDY["design"], cancellations=[1.0, 0.5]))


def test_the_required_rate_is_the_limit_at_which_the_design_just_works():
    """``required_rates`` at an Hs: with the drive's limit a hair above it the design finds a
    candidate whose linear limiting Hs reaches that Hs; a hair below, none."""
    from cranedrake.operability.design import candidate_responses, required_rates

    st = _small_study()
    responses = candidate_responses(st)
    cands, _, (sw, rt, slew), _ = responses
    hs = 1.5
    luff, _ = required_rates(st, hs, math.radians(5.0), responses)
    # 0 where the crane works with the controller off (the boom fixed needs no rate)
    assert np.all(np.isfinite(luff)) and np.all(luff >= 0) and np.any(luff > 0)
    from cranedrake.operability.design import linear_limiting_hs

    for factor, reaches in ((1.0001, True), (0.9999, False)):
        for i in np.flatnonzero(luff[0] > 0):
            criteria = dataclasses.replace(st.criteria, luff_rate=float(luff[0, i]) * factor)
            limited = dataclasses.replace(st, criteria=criteria)
            lim = linear_limiting_hs(limited, sw, rt, math.radians(5.0), slew)[:, 0, i]
            assert bool(np.any(lim >= hs)) is reaches


def test_a_sea_state_s_required_rate_makes_its_top_hs_just_workable():
    """``sea_state_rates``: for the North Atlantic's sea state 3 (Hs up to 1.25 m, Tp 7.5 s,
    on the small study's grid) the luff rate each heading needs is ``required_rates`` at its
    top Hs, and with the drive's limit a hair above it the design reaches 1.25 m at that Tp;
    a hair below, not."""
    from cranedrake.operability.design import (
        candidate_responses,
        linear_limiting_hs,
        required_rates,
        sea_state_rates,
    )

    st = _small_study()
    responses = candidate_responses(st)
    _, _, (sw, rt, slew), _ = responses
    five = math.radians(5.0)
    rates = sea_state_rates(st, (five,), responses)  # (1, R, 2, J)
    row = list(st.sea_table.labels).index("3")
    assert st.sea_table.tp[row] == st.grid.tp[0] and st.sea_table.hs_max[row] == 1.25
    luff = required_rates(st, 1.25, five, responses)[0][:, 0]
    np.testing.assert_array_equal(rates[0, row, 0], luff)
    for j in np.flatnonzero(luff > 0):
        for factor, reaches in ((1.0001, True), (0.9999, False)):
            criteria = dataclasses.replace(st.criteria, luff_rate=float(luff[j]) * factor)
            limited = dataclasses.replace(st, criteria=criteria)
            lim = linear_limiting_hs(limited, sw, rt, five, slew)[:, j, 0]
            assert bool(np.any(lim >= 1.25)) is reaches


def test_the_optimal_bound_dominates_every_candidate_of_the_design():
    """The Wiener bound (``operability.optimal``) is the best any linear luff controller can do
    with the drive: every candidate of the design (each (k, tau, w) on eq 5.6's loop, the
    controller off included) has a linear limiting Hs at or below it, in every cell and at
    both limits; with the rate free the bound is the grid's top (full cancellation)."""
    from cranedrake.operability import optimal
    from cranedrake.operability.design import candidate_responses, linear_limiting_hs

    st = _small_study()
    _, _, (sw, rt, slew), _ = candidate_responses(st)
    fronts = optimal.front(st)
    for t in st.criteria.significant_swing:
        bound = optimal.limiting_hs(st, t, fronts)
        cands = np.minimum(linear_limiting_hs(st, sw, rt, t, slew), st.grid.hs[-1])
        assert np.all(cands <= bound * (1 + 1e-6))
    free = dataclasses.replace(st, criteria=dataclasses.replace(st.criteria, luff_rate=None))
    assert np.all(optimal.limiting_hs(free, math.radians(2.0)) == st.grid.hs[-1])
    pct = optimal.operability_bound(st, fronts)
    assert pct.shape == (2,) and np.all((0 <= pct) & (pct <= 100)) and pct[1] >= pct[0]


def _lqr_variances(cargo, g, r, wd, zd, intensity):
    """The swing and luff-rate variances of the LQR on the planar pendulum with a known
    second-order shaping filter (d'' + 2 zd wd d' + wd^2 d = wd^2 e, E[e e] = intensity delta),
    states [q, q', c, d, d'] (theta = q - (c + d) / l, q'' + 2 mu q' + w0^2 q = w0^2 (c + d) /
    l, the boom's tip motion c' = u, beta' = g u), written here on scipy.linalg."""
    import scipy.linalg

    l, mu, w0 = cargo.cable_length, cargo.damping, cargo.natural_frequency
    a = np.zeros((5, 5))
    a[0, 1], a[1, 0], a[1, 1], a[1, 2], a[1, 3] = 1.0, -(w0**2), -2 * mu, w0**2 / l, w0**2 / l
    a[3, 4], a[4, 3], a[4, 4] = 1.0, -(wd**2), -2 * zd * wd
    b = np.zeros((5, 1))
    b[2, 0] = 1.0
    bw = np.zeros((5, 1))
    bw[4, 0] = wd**2
    h = np.array([[1.0, 0.0, -1.0 / l, -1.0 / l, 0.0]])
    # a tip offset costs nothing (P(0) = 0): a 1e-9 weight on c keeps the Riccati pencil regular
    q = h.T @ h + np.diag([0.0, 0.0, 1e-9, 0.0, 0.0])
    rr = np.array([[r * g**2]])
    p = scipy.linalg.solve_continuous_are(a, b, q, rr)
    k = np.linalg.solve(rr, b.T @ p)
    sigma = scipy.linalg.solve_continuous_lyapunov(a - b @ k, -bw @ bw.T * intensity)
    return (h @ sigma @ h.T).item(), (g**2 * k @ sigma @ k.T).item()


def test_the_causal_optimum_is_the_lqr_of_scipy_linalg():
    """The causal (H2) optimum of ``operability.optimal`` by Wiener-Hopf on the bilinear grid
    against the state-space LQR with the shaping filter's states known (scipy's Riccati
    solver): the rate variance within 0.5 %, the swing within 1 % where the control leaves
    it well above the grid's accuracy (the swing at r = 0.01 is a difference of nearly equal
    terms: 4 % measured, not asserted); the rate factor M against Psi to round-off."""
    from cranedrake.operability import optimal

    cargo = params.Cargo(27.1, 0.001, 1e4, 9.81)
    g, wd, zd, intensity = 0.04, 0.7, 0.15, 0.3
    w, _ = optimal.causal_grid(cargo.natural_frequency)
    hd = wd**2 / (-(w**2) + 2j * zd * wd * w + wd**2)
    disturbance = intensity / math.pi * np.abs(hd) ** 2  # one-sided
    for r in (1.0, 100.0):
        m = optimal.rate_factor(w, cargo, g, r)[0]
        psi = np.abs(seas.linear.pendulum_transfer(w, cargo)) ** 2 + r * (g * w) ** 2
        np.testing.assert_allclose(np.abs(m) ** 2, psi, rtol=1e-10)
        swing, rate = optimal.causal_powers(disturbance, cargo, g, [r])
        lqr_swing, lqr_rate = _lqr_variances(cargo, g, r, wd, zd, intensity)
        assert swing[0] == pytest.approx(lqr_swing, rel=0.01)
        assert rate[0] == pytest.approx(lqr_rate, rel=0.005)
    rate = optimal.causal_powers(disturbance, cargo, g, [0.01])[1]
    assert rate[0] == pytest.approx(_lqr_variances(cargo, g, 0.01, wd, zd, intensity)[1], rel=0.005)


def test_the_causal_front_lies_behind_the_non_causal_one():
    """Knowing the sea in advance can only help: at every (heading, Tp) of a study the causal
    optimum's swing is no less than the non-causal front's at the same luff rate, and its
    operability no higher than the Wiener bound."""
    from cranedrake.operability import optimal

    st = _small_study()
    nc, ca = optimal.front(st), optimal.causal_front(st)
    for j in range(nc[0].shape[1]):
        for i in range(nc[0].shape[2]):
            order = np.argsort(nc[1][:, j, i])
            inside = ca[1][:, j, i] <= nc[1][order[-1], j, i]
            at_rate = np.interp(ca[1][:, j, i], nc[1][order, j, i], nc[0][order, j, i])
            assert np.all(at_rate[inside] <= ca[0][inside, j, i] * (1 + 1e-3))
    causal, wiener = optimal.operability_bound(st, ca), optimal.operability_bound(st, nc)
    assert np.all(causal <= wiener + 1e-9) and np.all(causal >= 0)
    undamped = dataclasses.replace(st.crane, cargo=dataclasses.replace(st.crane.cargo, damping=0.0))
    with pytest.raises(params.ParameterError, match="cargo damping"):
        optimal.causal_front(dataclasses.replace(st, crane=undamped))
