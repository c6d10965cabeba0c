"""The transfer study (``landing.study``): each criterion of a safe landing, lift-off and
transfer decides the verdict alone, the limiting Hs between the Hs simulated, the percent of
the North-Atlantic table's time below it by hand, and the table's seas (a small study in the
landing lanes: ``test_landing_lanes``, where the kernel is compiled once)."""

import math

import pytest

from cranedrake.files.scenario import load_scenario
from cranedrake.landing import study
from cranedrake.params import ParameterError
from cranedrake.params.landing import Container
from cranedrake.physics.hoist import dynamic_amplification
from cranedrake.seas.sea_tables import north_atlantic

SAFE = {
    "impact_speed_m_s": 0.3, "landing_snap_load_factor": 1.2, "lift_snap_load_factor": 1.3,
    "lifted": True, "rehit": False, "lifted_time_s": 200.0, "approach_swing_deg": 3.0,
    "lift_swing_deg": 2.0,
}  # fmt: skip
C = Container()


@pytest.mark.parametrize(
    "change, landing, liftoff, transfer",
    [
        ({}, True, True, True),
        ({"impact_speed_m_s": 0.62}, False, True, False),  # above 2 ft/s
        ({"impact_speed_m_s": math.nan}, False, True, False),  # never landed
        ({"landing_snap_load_factor": 1.6}, False, True, False),  # above the DAF 1.55
        ({"rehit": True}, True, False, False),
        ({"lift_snap_load_factor": 1.6}, True, False, False),
        ({"lifted": False, "lift_snap_load_factor": math.nan}, True, False, False),
        ({"lifted_time_s": 601.0}, True, True, False),  # outside the window
    ],
)
def test_each_criterion_decides_alone(change, landing, liftoff, transfer):
    v = study.transfer_verdict({**SAFE, **change}, study.TransferCriteria(), C)
    assert (v["landing_safe"], v["liftoff_safe"], v["transfer_safe"]) == (
        landing, liftoff, transfer,
    )  # fmt: skip


@pytest.mark.parametrize(
    "change, landing, liftoff",
    [({}, True, True), ({"approach_swing_deg": 5.5}, False, True),
     ({"lift_swing_deg": 6.0}, True, False)],
)  # fmt: skip
def test_a_swing_limit_counts_only_when_given(change, landing, liftoff):
    m = {**SAFE, **change}
    assert study.transfer_verdict(m, study.TransferCriteria(), C)["transfer_safe"]
    v = study.transfer_verdict(m, study.TransferCriteria(swing_limit_deg=5.0), C)
    assert (v["landing_safe"], v["liftoff_safe"]) == (landing, liftoff)


def test_the_snap_limit_is_the_lifting_guidelines_daf_unless_given():
    assert study.TransferCriteria().snap(C) == pytest.approx(dynamic_amplification(C.mass / 1e3))
    assert 1.55 < study.TransferCriteria().snap(C) < 1.56  # 20.3 t: 1 + 0.25 sqrt(100 / 20.3)
    assert study.TransferCriteria(snap_limit=2.0).snap(C) == 2.0


def test_the_limiting_hs_is_the_crossing_between_the_hs_simulated():
    hs = [0.5, 1.0, 1.5, 2.0]
    assert study.limiting_hs(hs, [1.0, 1.0, 0.85, 0.2]) == pytest.approx(1.0 + 0.5 * 0.05 / 0.15)
    assert study.limiting_hs(hs, [1.0] * 4) == 2.0
    assert study.limiting_hs(hs, [0.9, 1.0, 1.0, 1.0]) == 0.0
    with pytest.raises(ParameterError, match="hs"):
        study.limiting_hs([1.0, 0.5], [1.0, 1.0])


def test_the_percent_of_the_north_atlantic_time_by_hand():
    """Bales's table: SS2 7.2 %, SS3 22.4 % (Hs to 1.25 m), SS4 28.7 % (1.25-2.5 m)."""
    table = north_atlantic()
    assert study.percent_transfer(table, 1.25) == pytest.approx(7.2 + 22.4)
    assert study.percent_transfer(table, 1.875) == pytest.approx(7.2 + 22.4 + 28.7 / 2)
    assert study.percent_transfer(table, 0.0) == 0.0


def test_the_table_s_seas_take_the_most_probable_period_of_their_band():
    s = load_scenario("scenarios/tacs_landing_ss3.yaml").landing
    seas = study.table_seas(north_atlantic(), [0.875, 1.875, 20.0], s.sea)
    assert [x.tp for x in seas] == [7.5, 8.8, 16.4]
    assert [x.hs for x in seas] == [0.875, 1.875, 20.0]
    assert all(x.heading == s.sea.heading and x.spectrum == s.sea.spectrum for x in seas)


def test_a_sea_state_s_period_spread_is_three_periods_of_its_lognormal():
    """Sea state 3's Tp from its 5th to its 95th percentile (Bales) as a lognormal, at
    Gauss-Hermite's three points: their weights sum to 1, and they give log Tp's mean and
    variance exactly (the moments the swing study's ``spread`` puts on its 41 cells);
    ``table_seas`` gives them in order at each Hs."""
    import numpy as np

    from cranedrake.seas.sea_tables import SPREAD_Z95, period_points, spread

    table = north_atlantic()
    row = table.labels.index(next(x for x in table.labels if "3" in x))
    points = period_points(table, row)
    tps, ws = np.array([p for p, _ in points]), np.array([w for _, w in points])
    assert ws.sum() == pytest.approx(1.0) and tps[0] < tps[1] < tps[2]
    lo, hi = np.log(table.tp_range[row])
    mu, sd = (lo + hi) / 2, (hi - lo) / (2 * SPREAD_Z95)
    assert np.sum(ws * np.log(tps)) == pytest.approx(mu, rel=1e-12)
    assert np.sum(ws * (np.log(tps) - mu) ** 2) == pytest.approx(sd**2, rel=1e-12)
    # against the 41-cell spread of the same row: the same mean log period within its cells
    cells = spread(table)
    mine = [i for i, label in enumerate(cells.labels) if label.startswith(table.labels[row])]
    occ = np.asarray(cells.occurrence_pct)[mine]
    logs = np.log(np.asarray(cells.tp)[mine])
    assert np.sum(occ * logs) / np.sum(occ) == pytest.approx(mu, abs=1e-3)
    s = load_scenario("scenarios/tacs_landing_ss3.yaml").landing
    seas = study.table_seas(table, [0.875, 1.875], s.sea, period_spread=True)
    assert [x.hs for x in seas] == [0.875] * 3 + [1.875] * 3
    assert [x.tp for x in seas[:3]] == pytest.approx(tps.tolist())
    assert study.period_weights(table, True) == pytest.approx(tuple(ws))
    assert study.period_weights(table, False) == (1.0,)


def test_a_hs_s_share_is_its_periods_weighted():
    """``transfer_limit`` over the three periods of each Hs: the share the weighted mean of
    the periods' shares, by hand."""
    rows = []
    safe = {"naive": [(1, 1), (1, 0), (1, 1), (0, 0), (1, 1), (1, 1)]}  # per sea, two landings
    for sea, landings in enumerate(safe["naive"]):
        for ok in landings:
            rows.append({**SAFE, "mode": "naive", "sea": sea,
                         "impact_speed_m_s": 0.3 if ok else 0.9})  # fmt: skip
    w = (1 / 6, 2 / 3, 1 / 6)
    cell = study.transfer_limit(rows, [0.5, 1.0], north_atlantic(), study.TransferCriteria(),
                                C, "naive", 0, w)  # fmt: skip
    assert cell["transfer_safe"] == pytest.approx([w[0] + w[1] * 0.5 + w[2], w[1] + w[2]])
