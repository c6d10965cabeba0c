"""Scatter diagrams and period conventions (``seas.sea_tables``): T_p / T_z from each spectrum's
moments, Hs x Tz diagrams read in peak periods, and the Bales bins spread over their periods."""

import numpy as np
import pytest
from scipy.special import ndtr

from cranedrake import seas
from cranedrake.seas import sea_tables


def test_tp_over_tz_from_the_moments():
    """PM's closed form, (5 pi / 4)^(1/4); JONSWAP gamma 3.3: 1.2863 (the value the offshore
    standards quote); gamma 1 is PM; and an independent check: the mean zero up-crossing
    period of a long realisation of the JONSWAP sea (Rice: T_z is that of the crossings)."""
    assert sea_tables.tp_over_tz("pierson_moskowitz") == pytest.approx(
        sea_tables.pm_tp_over_tz(), rel=1e-8
    )
    assert sea_tables.tp_over_tz("jonswap", 3.3) == pytest.approx(1.2863, abs=2e-4)
    assert sea_tables.tp_over_tz("jonswap", 1.0) == pytest.approx(
        sea_tables.pm_tp_over_tz(), rel=1e-6
    )
    sea = seas.SeaState(hs=2.0, tp=10.0, components=2000, seed=3, band=(0.2, 6.0))
    waves = seas.realise(sea)
    dt, block, blocks = 0.05, 500, 800  # 20,000 s in blocks of 25 s
    # eta(t0 + m dt) = Re sum_k a_k e^(i p_k) e^(i w_k t0) e^(i w_k m dt): one matrix product
    # per block (the sum of 2000 cosines at 400,000 instants, as a loop over them would give)
    steps = np.exp(1j * np.outer(waves.omega, dt * np.arange(block)))
    start = waves.amplitude * np.exp(1j * waves.phase)
    eta = np.concatenate(
        [(start * np.exp(1j * waves.omega * (b * block * dt))) @ steps for b in range(blocks)]
    ).real
    up = np.count_nonzero((eta[:-1] < 0) & (eta[1:] >= 0))
    duration = dt * (block * blocks - 1)
    assert 10.0 / (duration / up) == pytest.approx(sea_tables.tp_over_tz("jonswap", 3.3), rel=0.02)


def test_an_hs_tz_scatter_diagram_is_read_in_peak_periods(tmp_path):
    path = tmp_path / "site.csv"
    path.write_text("# a site\nhs_m,tz_s,probability_pct\n1.0,6.0,60\n2.0,7.0,40\n")
    table = sea_tables.from_csv(path, "jonswap", 3.3)
    ratio = sea_tables.tp_over_tz("jonswap", 3.3)
    assert table.kind == "scatter" and np.allclose(table.tp, [6.0 * ratio, 7.0 * ratio])
    assert "Tz" in table.labels[0] and "1.2863" in table.source
    pm = sea_tables.from_csv(path, "pierson_moskowitz")
    assert pm.tp[0] == pytest.approx(6.0 * sea_tables.pm_tp_over_tz())


def test_spread_keeps_each_bin_s_occurrence_and_its_period_percentiles():
    table = sea_tables.north_atlantic()
    cells = sea_tables.spread(table)
    assert cells.occurrence_pct.sum() == pytest.approx(table.occurrence_pct.sum())
    for r, label in enumerate(table.labels):
        mine = np.array([lab.startswith(f"{label}:") for lab in cells.labels])
        assert cells.occurrence_pct[mine].sum() == pytest.approx(table.occurrence_pct[r])
        tp, occ = cells.tp[mine], cells.occurrence_pct[mine] / cells.occurrence_pct[mine].sum()
        lo, hi = table.tp_range[r]
        # The lognormal's 5th and 95th percentiles at the table's range (within a cell).
        assert np.sum(occ[tp < lo]) == pytest.approx(0.05, abs=0.02)
        assert np.sum(occ[tp > hi]) == pytest.approx(0.05, abs=0.02)


def test_spread_with_a_limit_flat_in_tp_is_the_bins_figure():
    """With the same limiting Hs at every period the periods do not matter: the spread figure
    is the bins' within the Hs sub-bands' discretisation (an eighth of a bin)."""
    table = sea_tables.north_atlantic()
    cells = sea_tables.spread(table)
    for lim in (0.3, 1.0, 2.0, 3.1):
        bins = table.percent_operable(np.full(table.tp.size, lim))
        spread = cells.percent_operable(np.full(cells.tp.size, lim))
        assert spread == pytest.approx(bins, abs=max(table.occurrence_pct) / 8 + 1e-9)
        assert spread <= bins + 1e-9  # a cell counts when all of it is workable


def test_bins_without_ranges_cannot_be_spread(tmp_path):
    path = tmp_path / "bins.csv"
    path.write_text(
        "sea_state,hs_min_m,hs_max_m,hs_mean_m,occurrence_pct,tp_most_probable_s\n1,0,1,0.5,100,8\n"
    )
    with pytest.raises(Exception, match="tp_min_s"):
        sea_tables.spread(sea_tables.from_csv(path))


def test_a_bad_tp_range_is_refused(tmp_path):
    path = tmp_path / "bins.csv"
    path.write_text(
        "sea_state,hs_min_m,hs_max_m,hs_mean_m,occurrence_pct,tp_most_probable_s,tp_min_s,"
        "tp_max_s\n1,0,1,0.5,100,8,9,12\n"
    )
    with pytest.raises(Exception, match="most probable"):
        sea_tables.from_csv(path)
    assert ndtr(sea_tables.SPREAD_Z95) == pytest.approx(0.95, rel=1e-12)
