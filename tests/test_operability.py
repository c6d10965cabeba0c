"""The operability study: sea-state tables, the crane's plane at a slew, the linear companion
against the batch engine, criteria and limiting Hs, the gain design, recovery, an end-to-end
study with its report, and the study file's checks."""

import json
import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import yaml
from conftest import READABLE_PX, chromium, shown_text_px

from cranedrake import cli, params, seas, stability
from cranedrake import operability as op
from cranedrake.lanes import planar as batch
from cranedrake.lanes.crane3d_inputs import Lane3d
from cranedrake.operability import evaluation, windows
from cranedrake.operability import releases as recovery_module
from cranedrake.operability.file import StudyFileError, load_study, parse_study
from cranedrake.operability.report import answer, answer_lines, headline, limit_text, write_outputs
from cranedrake.seas import linear, sea_tables
from cranedrake.seas.sea_tables import steepness_limit_hs
from cranedrake.seas.ship_motion import crane_plane_matrix, to_crane_plane

# -- sea-state tables --------------------------------------------------------------------------


def test_pm_tp_over_tz_is_that_of_the_spectrum_s_moments():
    """The closed form against the moments of the implemented spectrum, integrated far into
    its w^-3 tail (m2's) with the tail beyond added in closed form."""
    tp, w_max = 10.0, 200.0
    w = np.linspace(0.05, w_max, 2_000_001)
    s = seas.pierson_moskowitz(w, 1.0, tp)
    m0 = seas.spectra.moment(w, s, 0)
    m2 = seas.spectra.moment(w, s, 2) + s[-1] * w_max**5 / (2 * w_max**2)  # A w^-3 beyond
    tz = 2 * math.pi * math.sqrt(m0 / m2)
    assert sea_tables.pm_tp_over_tz() == pytest.approx(tp / tz, rel=1e-6)
    assert sea_tables.pm_tp_over_tz() == pytest.approx(1.4077, abs=1e-4)


def test_north_atlantic_and_the_thesis_table():
    na = sea_tables.north_atlantic()
    assert na.kind == "bins" and na.occurrence_pct.sum() == pytest.approx(99.8)
    # Workable up to 1.5 m: SS2 whole, SS3 whole, 0.25 / 1.25 of SS4.
    lim = np.full(len(na.labels), 1.5)
    assert na.percent_operable(lim) == pytest.approx(7.2 + 22.4 + 28.7 * 0.25 / 1.25)
    assert na.percent_operable(np.zeros(7)) == 0.0
    t11 = sea_tables.thesis_table_1_1()
    assert t11.occurrence_pct is None
    i3 = t11.labels.index("3")
    assert (t11.hs_min[i3], t11.hs_max[i3]) == pytest.approx((3.5 * 0.3048, 5.0 * 0.3048))
    assert t11.tp[i3] == pytest.approx(4.0 * sea_tables.pm_tp_over_tz())
    with pytest.raises(ValueError, match="occurrences must be given"):
        t11.percent_operable(np.ones(6))


def test_scatter_tables_and_their_checks(tmp_path):
    good = tmp_path / "scatter.csv"
    good.write_text("# a scatter diagram\nhs_m,tp_s,probability_pct\n1,8,60\n2,9,30\n3,10,10\n")
    t = sea_tables.from_csv(good)
    assert t.kind == "scatter"
    assert t.percent_operable([1.5, 2.0, 2.9]) == pytest.approx(90.0)
    bad = tmp_path / "bad.csv"
    bad.write_text("hs_m,tp_s,probability_pct\n1,8,60\n2,9,30\n")
    with pytest.raises(ValueError, match="summing to 100 %.*90.000"):
        sea_tables.from_csv(bad)
    missing = tmp_path / "missing.csv"
    missing.write_text("hs,tp\n1,8\n")
    with pytest.raises(ValueError, match="missing column"):
        sea_tables.from_csv(missing)
    text = tmp_path / "text.csv"
    text.write_text("hs_m,tp_s,probability_pct\n1,eight,100\n")
    with pytest.raises(ValueError, match="row 2, column tp_s"):
        sea_tables.from_csv(text)


def test_steepness_bound():
    """T_z >= 8.9 sqrt(Hs / g) at its limit."""
    tp = np.array([6.0, 10.0])
    hs = steepness_limit_hs(tp)
    assert tp / sea_tables.pm_tp_over_tz() == pytest.approx(8.9 * np.sqrt(hs / 9.81))


# -- the crane's plane at a slew ---------------------------------------------------------------


def test_crane_plane_at_any_slew():
    starboard = crane_plane_matrix()
    assert np.allclose(starboard, np.diag([1.0, 1.0, -1.0, -1.0, 1.0, 1.0]))
    bow = crane_plane_matrix(0.0)
    i = {n: seas.DOFS.index(n) for n in seas.DOFS}
    e = np.eye(6)
    assert np.allclose(bow @ e[i["pitch"]], e[i["roll"]])  # bow up lifts a boom over the bow
    assert np.allclose(bow @ e[i["surge"]], e[i["sway"]])  # surge is outboard
    port = crane_plane_matrix(-math.pi / 2)
    assert np.allclose(port @ e[i["roll"]], e[i["roll"]])  # starboard down lifts the port boom
    m = crane_plane_matrix(0.7)
    assert np.allclose(m @ m.T, np.eye(6))  # rotations within (surge, sway) and (roll, pitch)
    values = np.arange(12.0).reshape(6, 2)
    assert np.allclose(to_crane_plane(values, 0.7), m @ values)


# -- the linear companion against the batch engine ---------------------------------------------


def _harmonic_lane(feedback, omega_ratio=0.9, roll_deg=0.05, sway_m=0.02):
    crane = params.tacs1()
    crane = params.design_crane(
        crane.boom, params.Cargo(crane.cargo.cable_length, 0.01, crane.cargo.mass)
    )
    f = omega_ratio * crane.cargo.natural_frequency_hz
    motion = seas.from_harmonics(
        params.ShipMotion(
            roll=params.Harmonic(math.radians(roll_deg), f, 0.3),
            sway=params.Harmonic(sway_m, f, 1.1),
        )
    )
    return crane, motion


@pytest.mark.parametrize("controlled", [False, True])
def test_linear_swing_history_is_the_small_sea_limit_of_the_batch_engine(controlled):
    """A small harmonic sea: the batch engine's theta(t) against the linear model's history of
    the same motion (uncontrolled from rest, with its free oscillation; controlled after its
    transient)."""
    h = 0.05
    fb = params.DelayedFeedback(0.1, 2.5, h) if controlled else None
    crane, motion = _harmonic_lane(fb)
    horizon = 400.0
    res = batch.run_batch(
        [batch.Lane(crane, motion, fb)], horizon, sample_period=h, history_every=1
    )
    keep = res.t >= (200.0 if controlled else 0.0)
    lin = linear.linear_swing_history(motion, crane, res.t[keep], fb)
    nl = res.theta[0][keep]
    assert np.max(np.abs(nl)) > 1e-4
    assert np.max(np.abs(nl - lin)) < 0.03 * np.max(np.abs(nl))


def test_the_linear_companion_lags_a_sampled_delay_by_half_a_sample():
    """A coarse delay line (h = 0.5 s): the zero-order hold lags the delayed angle by h/2 on
    average, which the linear companion adds to tau. Against the batch engine after its
    transient: within 3 % (measured 1.9 %; the boom's PID tracking); without the h/2, 4.2 %
    off (the mutation the check is for)."""
    h = 0.5
    fb = params.DelayedFeedback(0.1, 2.5, h)
    crane, motion = _harmonic_lane(fb)
    res = batch.run_batch([batch.Lane(crane, motion, fb)], 400.0, sample_period=h, history_every=1)
    keep = res.t >= 200.0
    lin = linear.linear_swing_history(motion, crane, res.t[keep], fb)
    nl = res.theta[0][keep]
    assert np.max(np.abs(nl - lin)) < 0.03 * np.max(np.abs(nl))


def test_boom_rate_transfer_matches_the_batch_engine():
    """The linear luff rate (eq 5.14's rates through luff_for_tip_x) against the PID-driven
    boom's peak rate in the steady state of a small harmonic sea."""
    h = 0.01
    fb = params.DelayedFeedback(0.1, 2.5, h)
    crane, motion = _harmonic_lane(fb)
    res = batch.run_batch([batch.Lane(crane, motion, fb)], 500.0, statistics_from=300.0)
    w = motion.omega
    b_sway, b_roll = linear.boom_rate_transfer(w, crane, fb)
    i = {n: seas.DOFS.index(n) for n in seas.DOFS}
    rate = b_sway * motion.c[i["sway"]] + b_roll * motion.c[i["roll"]]
    t = np.linspace(300.0, 500.0, 20001)
    predicted = np.max(np.abs((np.exp(1j * np.multiply.outer(t, w)) @ rate).real))
    # Measured 0.6 %: the PID's tracking (the linear model's boom is ideal).
    assert res.peak_boom_rate[0] == pytest.approx(predicted, rel=0.02)


def test_a_realisation_scales_with_hs_exactly():
    table = seas.tacs1_proxy()
    unit = seas.ship_motion.crane_motion(
        seas.SeaState(hs=1.0, tp=9.0, seed=4), table, params.TACS_CRANE2_POSITION
    )
    big = seas.ship_motion.crane_motion(
        seas.SeaState(hs=2.5, tp=9.0, seed=4), table, params.TACS_CRANE2_POSITION
    )
    assert np.array_equal(unit.omega, big.omega)
    assert np.allclose(big.c, 2.5 * unit.c, rtol=1e-12, atol=0)


# -- criteria and limiting Hs ------------------------------------------------------------------


def test_limiting_hs_is_the_last_hs_before_the_first_failure():
    hs = (0.5, 1.0, 1.5, 2.0)
    lim, top = op.limiting_hs(hs, np.array([[1, 1, 0, 1], [0, 1, 1, 1], [1, 1, 1, 1]], bool))
    assert list(lim) == [1.0, 0.0, 2.0] and list(top) == [False, False, True]


SMALL = """
name: small
crane: {preset: tacs1, damping_per_s: 0.001}
grid:
  hs_step_m: 0.5
  hs_max_m: 1.0
  tp_s: {from_s: 7.5, to_s: 10, step_s: 2.5}
  headings_deg: [90]
  components: 60
duration_s: 120
warmup_s: 200
seeds: 2
sample_period_s: 0.05
controllers:
  - {name: uncontrolled, type: none}
  - {name: thesis, type: delayed_feedback, gain: 0.05, delay_s: 2.5}
  - {name: designed, type: designed}
design: {gains: [0.1, 0.2, 0.3], delay_fractions: [0.15, 0.25, 0.35]}
criteria:
  significant_swing_deg: [2, 5]
  luff_rate_rad_s: 0.05
weather_windows: {series: north_sea_2014, duration_h: 6, contingency_h: 2, alpha: 0.8}
"""


@pytest.fixture(scope="module")
def small_study():
    return parse_study(yaml.safe_load(SMALL), "")


@pytest.fixture(scope="module")
def small_result(small_study, tmp_path_factory):
    return op.run_operability(
        small_study, tmp_path_factory.mktemp("small") / "chunks", chunk_size=5
    )


def test_criteria_name_what_governs(small_study):
    st = small_study
    stats = np.zeros((int(np.prod(st.shape)), len(batch.STATISTICS)))
    stats[:, batch.STATISTICS.index("strike_time")] = np.nan
    sig = batch.STATISTICS.index("significant_theta")
    stats[:, sig] = math.radians(3.0)  # over 2 deg, under 5
    view = stats.reshape(st.shape + (-1,))
    view[1, 0, 0, 0, 1, batch.STATISTICS.index("strike_time")] = 50.0  # thesis, one seed struck
    view[2, 0, 1, 1, 0, batch.STATISTICS.index("peak_theta")] = np.nan  # designed: unreachable
    view[2, 0, 0, :, 1, batch.STATISTICS.index("peak_boom_rate")] = 0.08  # observed only
    # The rate is judged on its extreme over the exposure: 2 sigma = 0.025 rad/s in every seed
    # gives (Rayleigh, 3 h, p = 0.9) about 4.3 sigma = 0.054 rad/s, over the 0.05 limit.
    view[2, 0, 0, :, 1, batch.STATISTICS.index("significant_boom_rate")] = 0.025
    ev = op.evaluate(st, stats)
    assert ev.governing[0, 0, 0, 0, 0] == "significant swing" and not ev.workable[0, 0, 0, 0, 0]
    assert ev.workable[1, 0, 0, 0, 0]
    assert ev.governing[1, 1, 0, 0, 1] == "strike" and ev.strikes[1, 0, 0, 1] == 1
    assert ev.governing[1, 2, 0, 1, 0] == "reach"
    assert ev.governing[1, 2, 0, 0, 1] == "luff rate"
    n = st.criteria.exposure / st.crane.cargo.period
    level = 0.0125 * math.sqrt(-2 * math.log(1 - st.criteria.non_exceedance ** (1 / n)))
    assert ev.utilisation[1, 3, 2, 0, 0, 1] == pytest.approx(level / 0.05, rel=1e-9)
    assert ev.limiting_hs[1, 1, 0, 0] == 0.5 and ev.limiting_hs[1, 0, 0, 0] == 1.0
    assert ev.at_top[1, 0, 0, 0]
    # The extreme: the level x whose Rayleigh probability of not being exceeded by any of the
    # exposure's N maxima is the criteria's, (1 - exp(-x^2 / 2 sigma^2))^N = p.
    sigma, n = 0.5 * math.radians(3.0), st.criteria.exposure / st.crane.cargo.period
    x = ev.extreme[0, 0, 0, 0]
    assert (1 - math.exp(-(x**2) / (2 * sigma**2))) ** n == pytest.approx(
        st.criteria.non_exceedance, rel=1e-9
    )


def test_early_strikes_that_decide_a_limit(small_result):
    """A strike within one pendulum period of the stationary start is flagged; it decides a
    limiting Hs only at or below its column's first failure at the largest limit."""
    from cranedrake.operability import report

    r = small_result
    lanes = np.zeros(r.study.shape, dtype=bool)
    c, j, i = 0, 0, 0
    lim = r.evaluation.limiting_hs[-1, c, j, i]
    k_fail = int(np.searchsorted(np.asarray(r.study.grid.hs), lim + 1e-9))
    lanes[c, j, i, 0, :] = True
    below = report._below_limit(r, lanes)
    assert below[c, j, i, 0].tolist() == [k <= k_fail for k in range(len(r.study.grid.hs))]
    assert not report.early_strikes(r).any()  # the small study's runs strike nowhere


def test_criteria_values_by_hand(small_study):
    """Each criterion's utilisation against its definition, written out here: the excursion
    l sin(extreme) over its limit; the luff torque's dynamic part over the drive's torque
    beyond the static moment; the combined figure weighted by the headings' probabilities."""
    static = abs(small_study.static_torque)
    st = replace(
        small_study,
        criteria=replace(small_study.criteria, max_excursion=2.0, luff_torque=2.0 * static),
    )
    stats = np.zeros((int(np.prod(st.shape)), len(batch.STATISTICS)))
    stats[:, batch.STATISTICS.index("strike_time")] = np.nan
    sig = math.radians(3.0)
    stats[:, batch.STATISTICS.index("significant_theta")] = sig
    stats[:, batch.STATISTICS.index("peak_torque_change")] = 4.0e5
    ev = op.evaluate(st, stats)
    p, exposure, period = st.criteria.non_exceedance, st.criteria.exposure, st.crane.cargo.period
    extreme = 0.5 * sig * math.sqrt(-2 * math.log(1 - p ** (period / exposure)))
    u = ev.utilisation[1, :, 1, 0, 0, 0]  # the thesis's gains, 5 deg
    names = list(op.CRITERIA)
    length = st.crane.cargo.cable_length
    assert u[names.index("excursion")] == pytest.approx(length * math.sin(extreme) / 2.0)
    assert u[names.index("luff torque")] == pytest.approx(4.0e5 / static)  # 2 static - static
    assert ev.utilisation[1, names.index("luff torque"), 0, 0, 0, 0] == 0.0  # on its brake
    # Two headings, unequally likely: the combined figure is their weighted mean.
    data = yaml.safe_load(SMALL)
    data["grid"]["headings_deg"] = [90, 135]
    data["grid"]["heading_probability"] = [0.8, 0.2]
    two = parse_study(data, "")
    stats = np.zeros((int(np.prod(two.shape)), len(batch.STATISTICS)))
    stats[:, batch.STATISTICS.index("strike_time")] = np.nan
    view = stats.reshape(two.shape + (-1,))
    view[:, 0, ..., batch.STATISTICS.index("significant_theta")] = math.radians(1.0)
    view[:, 1, ..., batch.STATISTICS.index("significant_theta")] = math.radians(30.0)
    ev = op.evaluate(two, stats)
    assert not np.allclose(ev.percent[..., 0], ev.percent[..., 1])
    assert np.allclose(ev.combined, 0.8 * ev.percent[..., 0] + 0.2 * ev.percent[..., 1])


def test_linear_limiting_hs_by_hand(small_study):
    """The design's limit from its linear statistics, written out: the first of the swing's
    extreme over the exposure (with ``swing_statistic: extreme``) reaching the threshold, the
    swing's extreme reaching max_swing, and the luff rate's extreme reaching its limit."""
    st = replace(
        small_study,
        criteria=replace(
            small_study.criteria, swing_statistic="extreme", max_swing=math.radians(6.0)
        ),
    )
    p, exposure, period = st.criteria.non_exceedance, st.criteria.exposure, st.crane.cargo.period

    def extreme(significant):
        return 0.5 * significant * math.sqrt(-2 * math.log(1 - p ** (period / exposure)))

    sw, rt = math.radians(0.8), 0.02  # per metre of Hs: the rate governs at 5 and 8 deg
    for threshold in (math.radians(2.0), math.radians(5.0), math.radians(8.0)):
        want = min(threshold / extreme(sw), math.radians(6.0) / extreme(sw), 0.05 / extreme(rt))
        assert float(op.linear_limiting_hs(st, sw, rt, threshold)) == pytest.approx(want)
    assert 0.05 / extreme(rt) < math.radians(5.0) / extreme(sw)  # the rate's term is tested
    # a slow luff: the threshold's own term decides, on the swing's extreme (not 2 sigma)
    slow = 0.005
    for threshold in (math.radians(2.0), math.radians(5.0)):
        want = threshold / extreme(sw)
        assert want < min(math.radians(6.0) / extreme(sw), 0.05 / extreme(slow))
        assert float(op.linear_limiting_hs(st, sw, slow, threshold)) == pytest.approx(want)
    # significant: the threshold bounds 2 sigma itself
    plain = replace(small_study, criteria=replace(small_study.criteria, luff_rate=None))
    assert float(op.linear_limiting_hs(plain, sw, rt, math.radians(2.0))) == pytest.approx(2.5)


def test_crane_tip_criteria_on_their_own_period(small_study):
    """The tip's height judged on its extreme over the exposure about its own zero-crossing
    period, T_z = 2 pi sigma_z / sigma_z' (here 8 s: its rate's 2 sigma is 2 pi / 8 times its
    height's), not the pendulum's; the cargo's excursion about the shorter of the two."""
    st = replace(
        small_study,
        criteria=replace(
            small_study.criteria, max_tip_heave=0.5, max_tip_velocity=0.6, max_cargo_excursion=2.0
        ),
    )
    stats = np.zeros((int(np.prod(st.shape)), len(batch.STATISTICS)))
    stats[:, batch.STATISTICS.index("strike_time")] = np.nan
    view = stats.reshape(st.shape + (-1,))
    col = {name: batch.STATISTICS.index(name) for name in evaluation.TIP_STATISTICS.values()}
    view[..., col["significant_tip_heave"]] = 0.1
    view[..., col["significant_tip_heave_rate"]] = 0.1 * 2 * math.pi / 8.0
    view[..., col["significant_cargo_excursion"]] = 0.3
    view[0, 0, 1, :, 1, col["significant_tip_heave"]] = 0.4  # one cell's tip heaves more
    ev = op.evaluate(st, stats)
    p, exposure = st.criteria.non_exceedance, st.criteria.exposure

    def level(sig, period):
        return 0.5 * sig * math.sqrt(-2 * math.log(1 - p ** (period / exposure)))

    assert ev.tip_extreme["tip_heave"][0, 0, 0, 0] == pytest.approx(level(0.1, 8.0), rel=1e-9)
    assert ev.tip_extreme["cargo_excursion"][0, 0, 0, 0] == pytest.approx(
        level(0.3, min(8.0, st.crane.cargo.period)), rel=1e-9
    )
    assert ev.tip_heave[0, 0, 1, 1] == pytest.approx(0.4)
    # 0.4 m at T_z 32 s (its rate unchanged): about 4 sigma = 0.8 m > 0.5 m
    assert ev.governing[1, 0, 0, 1, 1] == "tip heave" and not ev.workable[1, 0, 0, 1, 1]
    assert ev.workable[1, 0, 0, 0, 1] and ev.workable[1, 0, 0, 1, 0]
    u = ev.utilisation[1, list(op.CRITERIA).index("tip velocity"), 0, 0, 0, 0]
    assert u == pytest.approx(level(0.1 * 2 * math.pi / 8.0, 8.0) / 0.6, rel=1e-9)


def test_the_designed_gains_meet_the_margin_and_beat_the_search(small_study, small_result):
    """The schedule maximises, per cell, the least over the study's limits (2 and 5 deg) of a
    candidate's linear limiting Hs over the best any candidate reaches there: recomputed here
    candidate by candidate from eq 5.6's spectral estimates."""
    sch = small_result.schedule
    st = small_study
    assert np.all((sch.gain == 0) | (sch.damping_ratio >= st.design.min_damping_ratio))
    assert sch.thresholds == st.criteria.significant_swing and sch.model == "eq 5.6"
    h, cargo = st.sample_period, st.crane.cargo
    fine = op.spectral_inputs(st, op.study.SPECTRAL_POINTS)
    inputs = op.spectral_inputs(st, st.design.points)
    delays = np.unique(
        np.maximum(1, np.round(np.array(st.design.delay_fractions) * cargo.period / h)) * h
    )
    for j, i in np.ndindex(*sch.gain.shape):
        rows = [(0.0, 0.0, [
            float(op.linear_limiting_hs(
                st, linear.significant_from_inputs(fine[j][i], st.crane, None), 0.0, t))
            for t in st.criteria.significant_swing
        ])]  # fmt: skip
        for k in st.design.gains:
            for tau in delays:
                ratio = stability.damping_map(
                    np.array([k]), np.array([tau + h / 2]), cargo.natural_frequency, cargo.damping
                ).damping_ratio[0, 0]
                if not ratio >= st.design.min_damping_ratio:
                    continue
                fb = params.DelayedFeedback(k, float(tau), h)
                sw = linear.significant_from_inputs(inputs[j][i], st.crane, fb)
                rt = linear.boom_rate_from_inputs(inputs[j][i], st.crane, fb)
                rows.append((k, float(tau), [
                    float(op.linear_limiting_hs(st, sw, rt, t))
                    for t in st.criteria.significant_swing
                ]))  # fmt: skip
        best = np.max([r[2] for r in rows], axis=0)
        scores = [min(np.array(r[2]) / best) for r in rows]
        m = int(np.argmax(scores))
        assert sch.score[j, i] == pytest.approx(scores[m], rel=1e-9)
        assert (sch.gain[j, i], sch.delay[j, i]) == pytest.approx(rows[m][:2])
        assert sch.limiting_hs_by_threshold[:, j, i] == pytest.approx(rows[m][2], rel=1e-9)
    # Judged at both limits, the design gives up some of the best 5 deg limit for 2 deg.
    assert np.all(sch.limiting_hs <= np.nanmax(sch.tradeoff, axis=0) + 1e-12)


def test_small_study_end_to_end(small_study, small_result, tmp_path):
    r = small_result
    ev = r.evaluation
    assert ev.sig_mean.shape == (3, 1, 2, 2)
    assert np.all((ev.percent >= 0) & (ev.percent <= 100))
    # A stricter limit never allows more.
    assert np.all(ev.limiting_hs[0] <= ev.limiting_hs[1])
    # The linear companion on the same realisations at the smallest Hs: within 10 %.
    assert np.max(r.linear_vs_nonlinear()) < 0.10
    keys = headline(r)
    for key in (
        "pct_uncontrolled_5deg",
        "pct_thesis_gains_5deg",
        "pct_designed_5deg",
        "limiting_hs_tp10_uncontrolled_m",
        "limiting_hs_tp10_designed_m",
        "linear_vs_nonlinear_rel_diff",
        "study_wall_s",
        "runs",
    ):
        assert key in keys
    assert keys["runs"] == 24
    files = write_outputs(r, tmp_path)
    assert {
        "operability.html",
        "cells.csv",
        "limiting_hs.csv",
        "operability.csv",
        "gain_schedule.csv",
        "required_rates.csv",
        "required_rates.png",
        "required_rates_by_sea_state.csv",
        "required_rates_by_sea_state.png",
        "recovery.csv",
        "summary.json",
        "limiting_hs_polar_5deg.png",
        "sea_check.png",
        "governing_cells.png",
    } <= set(files)
    summary = json.loads((tmp_path / "summary.json").read_text())["operability"]
    assert summary["runs"] == 24
    # The crane maker's table: one row per (limit, Hs, heading, Tp); a bigger sea needs at
    # least the rate of a smaller one (the best candidate's rate grows in proportion to Hs).
    rows = (tmp_path / "required_rates.csv").read_text().strip().splitlines()
    g = small_study.grid
    assert len(rows) == 1 + 2 * len(g.hs) * len(g.headings) * len(g.tp)
    need = r.schedule.required_rates  # (T, K, 2, J, I)
    finite = np.isfinite(need[:, 1:]) & np.isfinite(need[:, :-1])
    assert np.all(need[:, 1:][finite] >= need[:, :-1][finite] - 1e-12)
    # Per sea state: a row per (limit, sea state, every heading and each), "every" the worst.
    rows = (tmp_path / "required_rates_by_sea_state.csv").read_text().strip().splitlines()
    table = small_study.sea_table
    assert len(rows) == 1 + 2 * len(table.labels) * (1 + len(g.headings))
    by_state = r.schedule.required_rates_by_sea_state  # (T, R, 2, J)
    first = rows[1].split(",")
    worst = np.max(by_state[0, 0, 0])
    assert first[6] == "every" and (
        first[7] == "nan" if np.isnan(worst) else float(first[7]) == pytest.approx(worst, 1e-3)
    )
    # The weather windows of each controller's limits (operability.windows), as computed alone.
    ww = small_study.weather_windows
    for c, ctrl in enumerate(small_study.controllers):
        alone = windows.analyse(
            ww.series, ww.operation, ev.limiting_hs[1, c], small_study.grid.headings,
            np.asarray(small_study.grid.tp),
        )  # fmt: skip
        assert summary["windows_5deg"][ctrl.name]["p_start"] == alone.p_start
        assert keys[("windows_5deg", ctrl.name, "mean_wait_h")] == alone.mean_wait_h
    assert "weather_windows.csv" in files
    assert 0 <= keys["early_strikes_below_limit"] <= keys["stationary_start_early_strikes"]
    rows = (tmp_path / "weather_windows.csv").read_text().splitlines()
    assert len(rows) == 1 + 2 * 3 and rows[0].startswith("controller,significant_swing")
    assert "Weather windows" in (tmp_path / "operability.html").read_text()
    # The design against its check: the median relative difference of the designed
    # controller's linear and time-domain limits, where the runs found one inside the grid.
    c = r.controller_index("designed")
    rel, within = [], []
    for t in range(2):
        check, design = ev.limiting_hs[t, c], r.schedule.limiting_hs_by_threshold[t]
        for j, i in np.ndindex(*check.shape):
            if check[j, i] > 0 and not ev.at_top[t, c, j, i]:
                rel.append(abs(design[j, i] - check[j, i]) / check[j, i])
                within.append(check[j, i] <= design[j, i] < check[j, i] + 0.5)  # the Hs step
    assert rel  # the small study has limits inside its grid
    assert keys["design_vs_check_limit_rel_diff"] == pytest.approx(np.median(rel))
    assert keys["design_within_check_step_pct"] == pytest.approx(100 * np.mean(within))
    cells = (tmp_path / "cells.csv").read_text().splitlines()
    assert len(cells) == 1 + 3 * 1 * 2 * 2
    # the table's time outside the grid's periods, from its first to its last
    share, _ = sea_tables.periods_outside(small_study.sea_table, g.tp[0], g.tp[-1])
    assert ev.spread_outside_pct == pytest.approx(100 * share) and 0 < share < 1
    # The extreme's standard error from the seeds: its relative error is the significant
    # swing's (the extreme is proportional to sigma).
    sig = r.column("significant_theta")  # planar: the in-plane swing
    rel = np.std(sig, axis=3, ddof=1) / (np.mean(sig, axis=3) * math.sqrt(small_study.seeds))
    assert np.allclose(ev.extreme_se, ev.extreme * rel)


def test_the_answer_is_the_study_s_own(small_study, small_result):
    """The summary a user reads is built from the study's own limits, controllers and
    headings (not fixed to 5 deg, Tp 10 s and a controller named thesis): each percent is the
    evaluation's; the highest workable sea state per heading is the highest North-Atlantic
    code whose whole Hs band lies below the limit at its most probable period (the limit read
    linearly between the grid's periods, held beyond them), found here by hand; a limit off
    the grid reads "< first Hs" or "> last Hs"."""
    r, st = small_result, small_study
    a = answer(r)
    ev, g = r.evaluation, st.grid
    table = sea_tables.north_atlantic()
    for t, limit in enumerate(("2deg", "5deg")):
        for c, ctrl in enumerate(st.controllers):
            assert a[("pct_operable", limit, ctrl.name)] == ev.combined[t, c]
            lim = np.interp(table.tp, g.tp, ev.limiting_hs[t, c, 0])
            ok = [lab for lab, top, x in zip(table.labels, table.hs_max, lim) if top <= x]
            assert a[("highest_sea_state", limit, "90", ctrl.name)] == (ok[-1] if ok else None)
            for i, tp in enumerate(g.tp):
                text = a[("limiting_hs_m", limit, ctrl.name, "90", f"{tp:g}")]
                value = ev.limiting_hs[t, c, 0, i]
                if value == 0:
                    assert text == "< 0.5"
                elif ev.at_top[t, c, 0, i]:
                    assert text == "> 1"
                else:
                    assert text == f"{value:g}"
    assert limit_text(0.0, False, (0.25, 4.0)) == "< 0.25"
    assert limit_text(4.0, True, (0.25, 4.0)) == "> 4"
    assert limit_text(1.5, False, (0.25, 4.0)) == "1.5"
    lines = answer_lines(r)
    assert any("significant swing <= 2 deg" in line for line in lines)
    assert sum(line.strip().startswith("designed") for line in lines) == 2


@pytest.mark.skipif(chromium() is None, reason="headless Chromium is not installed")
def test_the_report_s_figures_read_at_its_width(small_result, tmp_path):
    """The operability report opened in headless Chromium at a laptop's width: every figure
    loads, and its smallest text (tick labels, legends) is shown at least READABLE_PX high."""
    write_outputs(small_result, tmp_path)
    shown = shown_text_px(tmp_path / "operability.html", tmp_path / "chromium")
    assert {"sea_check.png", "governing_cells.png", "limiting_hs_polar_5deg.png"} <= set(shown)
    small = {src: round(px, 1) for src, px in shown.items() if not px >= READABLE_PX}
    assert small == {}


def test_recovery_from_a_release(small_study):
    crane = small_study.crane
    fb = params.DelayedFeedback(0.05, 2.5, 0.05)
    near = op.near_boundary(crane, fb)
    assert near.gain == fb.gain and near.delay > fb.delay
    nominal = recovery_module._decay(crane, fb.gain, fb.delay, 0.05)
    assert (
        0.05 * nominal < recovery_module._decay(crane, near.gain, near.delay, 0.05) < 0.2 * nominal
    )
    rec = op.recovery(crane, [("thesis", fb)], angles=np.array([0.1, 0.3]))
    assert rec[0].largest_return == 0.3 and "every release" in rec[0].failure


def test_the_cli_runs_a_study_and_resumes_it(tmp_path, capsys):
    study = tmp_path / "tiny.yaml"
    study.write_text(SMALL.replace("name: small", "name: tiny").replace("seeds: 2", "seeds: 1"))
    assert cli.main(["operability", str(study), "--out", str(tmp_path / "out")]) == 0
    assert (tmp_path / "out" / "tiny" / "operability.html").exists()
    printed = capsys.readouterr().out
    assert "12 runs of 320 s" in printed
    assert "significant swing <= 5 deg" in printed  # the study's own answer
    assert cli.main(["operability", str(study), "--out", str(tmp_path / "out")]) == 0
    assert "0 chunks run now" in capsys.readouterr().out  # every chunk found done


# -- the study file's checks -------------------------------------------------------------------


def _parse(**changes):
    data = yaml.safe_load(SMALL)
    for key, value in changes.items():
        target = data
        *path, last = key.split(".")
        for p in path:
            target = target[p]
        if value is None:
            del target[last]
        else:
            target[last] = value
    return parse_study(data, "")


@pytest.mark.parametrize(
    "key, value, message",
    [
        ("grid.headings_deg", [], "grid.headings_deg: must be a non-empty list"),
        ("grid.headings_deg", [135, 90], "strictly increasing"),
        ("grid.tp_s", {"from_s": 10, "to_s": 9}, "to_s .* must be >= from_s"),
        ("grid.tp_s", {"from_s": 40, "to_s": 41}, "peak period in \\[1, 30\\]"),
        ("grid.hs_max_m", 0.1, "grid.hs_max_m.*>= the step"),
        ("criteria.significant_swing_deg", None, "significant_swing_deg: missing"),
        ("criteria.significant_swing", [5], "unknown key"),
        ("criteria.significant_swing_deg", ["5 deg"], "expected a list of numbers"),
        ("criteria.significant_swing_deg", [5, 2], "increasing"),
        ("controllers", [], "at least one"),
        ("duration_s", 100.01, "duration_s.*whole number of sample periods"),
        ("seeds", 0, "seeds.*>= 1"),
        ("sea_states", "thesis_table_1_1", "gives no occurrences"),
        ("sea_states", "nowhere.csv", "sea_states: expected"),
    ],
)
def test_bad_study_files_name_the_key(key, value, message):
    with pytest.raises(StudyFileError, match=message):
        _parse(**{key: value})


def test_bad_controllers_and_tables(tmp_path, small_study):
    with pytest.raises(StudyFileError, match="needs gain and delay_s"):
        _parse(controllers=[{"name": "x", "type": "delayed_feedback", "gain": 0.1}])
    with pytest.raises(StudyFileError, match="delay tau must be a whole number"):
        _parse(
            controllers=[{"name": "x", "type": "delayed_feedback", "gain": 0.1, "delay_s": 2.52}]
        )
    with pytest.raises(StudyFileError, match="gain k must be in \\(-1, 1\\)"):
        _parse(controllers=[{"name": "x", "type": "delayed_feedback", "gain": 1.0, "delay_s": 2.5}])
    bad = tmp_path / "table.csv"
    bad.write_text("hs_m,tp_s,probability_pct\n1,9,50\n")
    study = tmp_path / "s.yaml"
    study.write_text(SMALL + "sea_states: table.csv\n")
    with pytest.raises(StudyFileError, match="summing to 100 %"):
        load_study(study)
    # A table's sea states at periods the grid does not cover, within its Hs: refused.
    with pytest.raises(ValueError, match="grid.tp must be covering the periods"):
        replace(small_study, grid=replace(small_study.grid, tp=(11.0, 12.0)))
    # Waves longer than the RAO table knows.
    rao = small_study.rao
    n = int(np.searchsorted(rao.omega, 0.6))  # no waves longer than 10.5 s
    short = seas.RaoTable("short", rao.omega[n:], rao.heading, rao.rao[:, n:, :])
    with pytest.raises(ValueError, match="grid.tp must be within the RAO table short's freq"):
        replace(small_study, rao=short)
    # A heading outside a table that does not go round.
    half = seas.RaoTable("half", rao.omega, rao.heading[:19], rao.rao[:, :, :19])
    with pytest.raises(ValueError, match="grid.headings must be within the RAO table half"):
        replace(
            small_study, rao=half, grid=replace(small_study.grid, headings=(math.radians(270),))
        )


# -- the crane in three dimensions -------------------------------------------------------------

# the 3-D lanes cost several times the planar ones: a short warm-up (the study starts from the
# stationary response, so the swing is already stationary)
SMALL_3D = (
    SMALL.replace("name: small", "name: small3d\nmodel: 3d\nslew_deg: 70")
    .replace("warmup_s: 200", "warmup_s: 20")
    .replace(
        "  - {name: designed, type: designed}",
        "  - {name: both, type: delayed_feedback, gain: 0.2, delay_s: 2.5, slew_gain: 0.2,"
        " slew_delay_s: 2.5}\n  - {name: designed, type: designed}",
    )
)


def test_a_3d_study_runs_the_slewing_crane(tmp_path):
    study = parse_study(yaml.safe_load(SMALL_3D), "")
    assert study.crane3d is not None
    assert study.crane3d.slew_angle == pytest.approx(math.radians(20.0))  # 20 deg toward the bow
    assert study.crane3d.limits.luff_rate == 0.05  # the criterion is the drive's limit
    result = op.run_operability(study, tmp_path / "chunks", chunk_size=7)
    lanes = op.OperabilityLanes(study, op.feedback_table(study, result.schedule))
    lane = lanes.lanes(0, 1)[0]
    assert isinstance(lane, Lane3d) and lane.feedback is None
    both = lanes.lanes(2 * 8, 2 * 8 + 1)[0]  # the third controller's first lane
    assert both.feedback.slew.gain == 0.2 and both.feedback.luff.gain == 0.2
    ev = result.evaluation
    assert ev.sig_mean.shape == (4, 1, 2, 2)
    # The swing vector's significant value holds both planes'.
    sig_t = result.column("significant_theta").mean(axis=3)
    vector = np.hypot(result.column("significant_theta"), result.column("significant_phi"))
    assert np.allclose(ev.sig_mean, vector.mean(axis=3))
    assert np.all(ev.sig_mean > sig_t)
    # The 3-D schedule's swing is the vector's too: both planes of its linearised lane.
    sch = result.schedule
    assert sch.model == "3-D lane linearisation"
    j, i = 0, 1
    fb = params.DelayedFeedback(float(sch.gain[j, i]), float(sch.delay[j, i]), study.sample_period)
    transfer = op.design._lane3d_responses(study, fb if sch.gain[j, i] else None, {})
    inputs = op.spectral_inputs(study, study.design.points_3d, all_dofs=True)
    theta, phi, _, _ = linear.significants_from_transfer(inputs[j], transfer)[i]
    assert phi > 0.05 * theta
    assert sch.swing_per_m[j, i] == pytest.approx(math.hypot(theta, phi), rel=1e-9)
    assert np.all(np.isin(ev.governing, list(op.CRITERIA) + ["strike", "reach"]))
    (tmp_path / "out").mkdir()
    files = write_outputs(result, tmp_path / "out")
    assert "operability.html" in files


def test_slew_gains_need_the_3d_crane():
    with pytest.raises(StudyFileError, match="slew_gain and slew_delay_s are for the crane"):
        _parse(
            controllers=[
                {
                    "name": "x",
                    "type": "delayed_feedback",
                    "gain": 0.1,
                    "delay_s": 2.5,
                    "slew_gain": 0.1,
                    "slew_delay_s": 2.5,
                }
            ]
        )
    with pytest.raises(StudyFileError, match="crane3d: only with model: 3d"):
        _parse(crane3d={"house_inertia_kg_m2": 1e6})


STUDIES = sorted((Path(__file__).resolve().parents[1] / "studies").glob("*.yaml"))


@pytest.mark.parametrize("path", STUDIES, ids=lambda p: p.stem)
def test_shipped_study_files_load_as_before(path):
    """Every shipped study file loads after the package's reorganisation (CHANGELOG 0.2.0),
    with the default study's grid as its file states it."""
    study = load_study(path)
    assert study.name == path.stem and study.controllers
    if path.stem == "tacs_operability":
        names = [c.name for c in study.controllers]
        assert names == ["uncontrolled", "thesis", "inertial", "designed"]
        assert study.mru is not None and study.design.cancel_translation
        inertial = study.controllers[2]
        assert inertial.cancel_translation and inertial.slew_gain == 0.05
        assert study.grid.hs[0] == 0.25 and study.grid.hs[-1] == 4.0
        assert [round(math.degrees(h)) for h in study.grid.headings] == list(range(0, 181, 30))
        assert study.crane3d is not None and study.grid.spreading == 5
        assert study.criteria.swing_statistic == "extreme" and study.rao.name == "tacs1_bem"
    if path.stem == "tacs_planar_long_crested":
        assert [round(math.degrees(h)) for h in study.grid.headings] == [90, 135]
        assert study.crane3d is None and study.grid.spreading is None


def test_bracketing_gives_the_full_grid_s_limits_with_fewer_runs(tmp_path):
    """Hs 0.25-3 m in 0.25 m steps: the bracketed study's limiting Hs, governing criteria and
    percentages equal those of every cell run, from fewer runs; the cells above the first
    failure at the largest limit are marked not run."""
    data = yaml.safe_load(SMALL)
    data["grid"].update(hs_step_m=0.25, hs_max_m=3.0)
    data["controllers"] = data["controllers"][:2]
    data.update(seeds=1, warmup_s=0, duration_s=120)
    st = parse_study(data, "")
    some = op.run_operability(st, tmp_path / "bracketed")
    every = op.run_operability(st, tmp_path / "full", bracket=False)
    a, b = some.evaluation, every.evaluation
    assert np.array_equal(a.limiting_hs, b.limiting_hs) and np.array_equal(a.at_top, b.at_top)
    assert np.array_equal(a.percent, b.percent)
    assert b.ran.all() and 0 < a.ran.sum() < a.ran.size
    assert np.all(a.governing[:, ~a.ran] == "not run")
    # Below each first failure the two agree cell by cell.
    assert np.array_equal(a.workable[:, a.ran], b.workable[:, a.ran])


def test_a_transfer_section_reads_its_landing_scenario(tmp_path):
    """``transfer`` (landing.study): its scenario's landing, relative to the study file; a
    scenario without a landing, a bad Hs list and a bad mode each named by their key."""
    from pathlib import Path

    landing = Path(__file__).resolve().parents[1] / "scenarios" / "tacs_landing_ss3.yaml"
    data = yaml.safe_load(SMALL)
    data["transfer"] = {"scenario": str(landing), "hs_m": [0.5, 1.0], "seeds": 2,
                        "modes": ["naive", "routine"], "swing_limit_deg": 5}  # fmt: skip
    tr = parse_study(data, str(tmp_path / "s.yaml")).transfer
    assert tr.hs == (0.5, 1.0) and tr.seeds == 2 and tr.modes == ("naive", "routine")
    assert tr.criteria.swing_limit_deg == 5 and tr.setup.container.mass > 20_000
    assert parse_study(yaml.safe_load(SMALL), "").transfer is None
    plain = Path(__file__).resolve().parents[1] / "scenarios" / "tacs_fig6_5_controlled.yaml"
    for change, message in (
        ({"scenario": str(plain)}, "transfer.scenario: .* has no landing section"),
        ({"hs_m": [1.0, 0.5]}, "transfer.hs_m"),
        ({"modes": ["drop"]}, "transfer.modes"),
        ({"window_s": 1.0}, "transfer.window_s"),
    ):
        bad = {**data, "transfer": {**data["transfer"], **change}}
        with pytest.raises(StudyFileError, match=message):
            parse_study(bad, str(tmp_path / "s.yaml"))
