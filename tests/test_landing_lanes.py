"""The landing lanes (``lanes.landing``) against the landing diagram they must equal when it
is stepped alike, the compiled kernel against itself interpreted, the lift-off's re-hit that
the routine avoids, the lanes' bad inputs, a small transfer study on them
(``landing.study``), and the lanes against the MultibodyPlant scene they reduce
(``builders.landing_multibody``; here, where the kernel is compiled once)."""

import math
from dataclasses import replace

import numpy as np
import pytest
from test_landing_routine import FAST, HOIST, _sea, _tables

from cranedrake.builders.landing import LandingScene, simulate_landing
from cranedrake.builders.landing_multibody import compare_with_reduced
from cranedrake.files.scenario import load_scenario
from cranedrake.landing import study
from cranedrake.landing.routine import PHASES
from cranedrake.lanes.landing import STEP, LandingLane, run_landing_lanes
from cranedrake.lanes.stepping import HAVE_NUMBA
from cranedrake.params import ParameterError
from cranedrake.seas.sea_tables import north_atlantic

#: A raft heaving 1 m at 8 s: its deck rises at up to A w = 0.79 m/s, faster than the winch
#: lifts (0.5 m/s).
HEAVY = replace(_sea(), amplitude=np.array([1.0]))
SCENE = LandingScene(start_height=8.0)


def _raft_lane(mode, dwell=23.0):
    still, raft = _tables()
    routine = replace(FAST, mode=mode, dwell_s=dwell, hover_height=1.0)
    return LandingLane(HEAVY, still, raft, SCENE, hoist=HOIST, routine=routine)


def test_a_lane_is_the_diagram_stepped_alike():
    """Each mode, through every phase to the lift (and the naive lift's re-hit): the lane's
    record is the diagram's at the same fixed RK3 step (``simulate_landing(step=STEP)``) to
    round-off (measured: 1e-10 m over 100 s), its phases the same sample for sample, its
    criteria the same."""
    lanes = [_raft_lane(mode) for mode in ("naive", "routine", "routine_ahc")]
    metrics, records = run_landing_lanes(lanes, 100.0, keep=True)
    # stopped after the lift, a lane's record is the first part of the whole one
    _, short = run_landing_lanes(lanes, 100.0, keep=True, stop_after_lifted=2.0)
    for whole, part in zip(records, short, strict=True):
        n = part.t.size
        assert n < whole.t.size and int(part.phase[-1]) == PHASES.index("lifted")
        np.testing.assert_array_equal(part.state, whole.state[:, :n])
    for lane, m, rec in zip(lanes, metrics, records, strict=True):
        ref = simulate_landing(
            lane.sea, lane.crane, lane.lighter, 100.0, lane.scene, hoist=lane.hoist,
            routine=lane.routine, step=STEP,
        )  # fmt: skip
        assert rec.t.size == ref.t.size
        np.testing.assert_allclose(rec.state, ref.state, rtol=0, atol=1e-8)
        np.testing.assert_allclose(rec.loads, ref.loads, rtol=1e-8, atol=1e-3)  # [N]
        assert np.array_equal(rec.phase, ref.phase)
        assert int(rec.phase[-1]) == PHASES.index("lifted")
        for key, value in ref.metrics.items():
            if isinstance(value, float) and math.isfinite(value):
                assert m[key] == pytest.approx(value, rel=1e-8, abs=1e-9), key
            else:
                assert m[key] == value or (value != value and m[key] != m[key]), key


@pytest.mark.skipif(not HAVE_NUMBA, reason="numba is not installed")
def test_compiled_equals_interpreted():
    """A naive lane of the shipped SS3 landing (150 wave components) through its
    touchdown, 10 s: the compiled kernel (fastmath on the component sums) gives the
    interpreted one's record to 1e-9 m."""
    s = load_scenario("scenarios/tacs_landing_ss3.yaml").landing
    scene = replace(s.scene, start_height=1.5)  # down in about 7 s at 0.25 m/s
    lane = LandingLane(replace(s.sea, seed=3), s.crane_table, s.lighter_table, scene,
                       s.container, s.hoist, replace(s.routine, mode="naive"))  # fmt: skip
    (_, (fast,)), (_, (slow,)) = (
        run_landing_lanes([lane], 10.0, keep=True, compiled=c) for c in (True, False)
    )
    np.testing.assert_allclose(fast.state, slow.state, rtol=0, atol=1e-9)
    assert np.array_equal(fast.phase, slow.phase)
    assert np.max(fast.loads[1]) > 0 and fast.metrics["touchdown_phase"] == "descend"


def test_the_lift_off_avoids_the_re_hit_that_a_naive_lift_meets():
    """On the heavy raft a lift taken at the wrong phase is caught by the deck's next rise,
    or bounces back onto it off the snapped rope. Over five dwells (between a quarter and a
    half period apart), the naive lift, which goes when its dwell is over, re-hits at least
    once; the routine, which lifts only where its prediction clears the deck's next rises,
    never does, and every one of its lifts reaches the clearance."""
    dwells = (20.0, 21.0, 22.0, 23.0, 24.0)
    lanes = [_raft_lane(mode, dwell) for mode in ("naive", "routine") for dwell in dwells]
    metrics = run_landing_lanes(lanes, 100.0)
    naive, routine = metrics[: len(dwells)], metrics[len(dwells) :]
    assert all(m["lifted"] for m in metrics)
    assert sum(m["rehit"] for m in naive) >= 1
    assert not any(m["rehit"] for m in routine)


def test_bad_lanes_are_refused_by_name():
    lane = _raft_lane("naive")
    with pytest.raises(ParameterError, match="horizon"):
        run_landing_lanes([lane], 10.001)  # not a whole number of steps
    with pytest.raises(ParameterError, match="routine.period"):
        run_landing_lanes([lane], 9.0, h=0.03)  # 0.1 s is not 3.33 steps
    with pytest.raises(ParameterError, match="periods"):
        other = replace(lane, routine=replace(FAST, period=0.05, predictor_period=0.5))
        run_landing_lanes([lane, other], 10.0)
    with pytest.raises(ParameterError, match="lanes"):
        run_landing_lanes([], 10.0)


def test_a_small_study_s_rows_carry_their_verdicts():
    s = load_scenario("scenarios/tacs_landing_ss3.yaml").landing
    setup = replace(s, routine=replace(s.routine, dwell_s=10.0))
    criteria = study.TransferCriteria(window_s=150.0)
    seas = study.table_seas(north_atlantic(), [0.5], s.sea)
    rows = study.run_transfers(setup, seas, 2, ("naive", "routine"), criteria)
    assert [(r["seed"], r["mode"]) for r in rows] == [
        (0, "naive"), (0, "routine"), (1, "naive"), (1, "routine"),
    ]  # fmt: skip
    for r in rows:
        assert {k: r[k] for k in ("landing_safe", "liftoff_safe", "transfer_safe")} == (
            study.transfer_verdict(r, criteria, setup.container)
        )
        assert r["landed"]
    summary = study.summarise(rows, 1, ("naive", "routine"))
    assert summary[(0, "naive")]["landings"] == 2
    assert 0.0 <= summary[(0, "routine")]["transfer_safe"] <= 1.0
    with pytest.raises(ParameterError, match="modes"):
        study.run_transfers(setup, seas, 1, ("drop",))
    with pytest.raises(ParameterError, match="window_s"):
        study.TransferCriteria(window_s=5.0)


def test_the_transfer_s_operability_over_headings_and_its_report():
    """``landing.study.transfer_operability`` at two headings of one Hs: each heading's
    limiting Hs is the Hs simulated where every transfer is safe and 0 where fewer than the
    required share are, its percent the table's below that Hs, and the headings' weighted
    percent their mean by the weights; the operability report's section names each."""
    import math as _m

    from cranedrake.operability.report import _transfer_html

    s = load_scenario("scenarios/tacs_landing_ss3.yaml").landing
    setup = replace(s, routine=replace(s.routine, dwell_s=10.0))
    ts = study.TransferStudy(setup, (0.5,), 2, ("naive",), study.TransferCriteria(window_s=150.0))
    table = north_atlantic()
    weights = (0.25, 0.75)
    out = study.transfer_operability(ts, table, (_m.radians(90), _m.radians(180)), weights)
    total = 0.0
    for w, h in zip(weights, ("90", "180"), strict=True):
        cell = out["by_heading"][h]["naive"]
        assert cell["limiting_hs_m"] == (0.5 if cell["transfer_safe"][0] >= 0.95 else 0.0)
        assert cell["pct_transfer"] == pytest.approx(
            study.percent_transfer(table, cell["limiting_hs_m"])
        )
        total += w * cell["pct_transfer"]
    assert out["pct_transfer"]["naive"] == pytest.approx(total)
    text = _transfer_html(out, ["90", "180"])
    assert "The transfer to the lighter" in text and "90 deg" in text and "180 deg" in text


def test_the_reduced_model_s_impact_and_peak_tension_are_the_multibody_scene_s():
    """A naive landing in the shipped SS3 sea (150 components, both ships moving), to 1 s
    past the touchdown: the impact speeds agree within 1e-4 of each other and the peak
    tensions within 1e-4 (measured 1.5e-5 and 4e-6: the lanes' fixed 2.5 ms step against
    the plant's error-controlled one; the container lands flat, its four corners together,
    as the reduced model has them)."""
    s = load_scenario("scenarios/tacs_landing_ss3.yaml").landing
    (row,) = compare_with_reduced(s, seeds=(1,), start_height=3.0)
    assert row["impact_speed_m_s"][1] > 0.1  # it did land
    assert row["impact_speed_m_s_rel_diff"] < 1e-4
    assert row["snap_load_factor_rel_diff"] < 1e-4
