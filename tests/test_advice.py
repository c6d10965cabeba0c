"""Warnings that catch a wrong scenario or study (``cranedrake.advice``), each against an
independent computation of what it says, and the command's one-line form."""

import math
import subprocess
import sys
import warnings
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import yaml
from scipy.optimize import brentq
from test_operability import SMALL as OPERABILITY_SMALL

from cranedrake import advice, params, seas, stability
from cranedrake.advice import CranedrakeWarning
from cranedrake.files.scenario import load_scenario, parse_scenario
from cranedrake.operability.file import parse_study
from cranedrake.seas.sea_tables import pm_tp_over_tz, steepness_limit_hs

ROOT = Path(__file__).resolve().parents[1]
SEA = {"hs_m": 1.5, "tp_s": 9.0, "heading_deg": 90, "components": 40}


def _scenario(**changes):
    data = {
        "name": "case",
        "crane": {"preset": "tacs1", "damping_per_s": 0.001},
        "sea": dict(SEA),
        "ship": {"rao": "tacs1_proxy"},
        "horizon_s": 10,
    }
    data.update(changes)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CranedrakeWarning)
        return parse_scenario(data)


def test_zero_cargo_damping_in_an_irregular_sea_is_named_with_its_fix():
    quiet = _scenario()
    assert quiet.advice == ()
    bare = _scenario(crane={"preset": "tacs1"})  # the thesis's mu = 0
    (line,) = bare.advice
    assert line.startswith("crane.damping_per_s is 0") and "0.001" in line
    # the thesis's own sinusoids keep mu = 0 without a word: they are its figures
    assert _scenario(crane={"preset": "tacs1"}, sea={"resonant": {}}, ship=None).advice == ()
    with pytest.warns(CranedrakeWarning, match="damping_per_s is 0"):
        parse_scenario({"name": "c", "crane": {"preset": "tacs1"}, "sea": SEA, "horizon_s": 10})


def test_a_delay_off_the_good_region_suggests_the_stability_chart_s_best():
    """At 15 m the thesis's 2.5 s is tau/T = 0.32; the best delay for k = 0.05 is the one
    that maximises the damping: found here by a scan of eq 5.6's rightmost root, independent
    of ``stability.best_delay``'s refinement."""
    law = {"type": "delayed_feedback", "gain": 0.05, "delay_s": 2.5}
    assert _scenario(controller=law).advice == ()  # the thesis's 27 m cable
    crane = {"preset": "tacs1", "damping_per_s": 0.001, "cable_length_m": 15.0}
    (line,) = _scenario(crane=crane, controller=law).advice
    w0 = math.sqrt(params.tacs1().cargo.gravity / 15.0)
    taus = np.arange(0.5, 6.0, 0.01)
    damping = [-stability.rightmost_root(0.05, t, w0, 0.001).real for t in taus]
    best = taus[int(np.argmax(damping))]
    assert best == pytest.approx(2.07, abs=0.02)
    assert f"tau/T = {2.5 / (2 * math.pi / w0):.2f}" in line and "0.32" in line
    assert f"delay_s: {round(best, 2):g}" in line and "cranedrake stability --length 15" in line
    # a delay that destabilises the loop: its rightmost root in the right half-plane
    unstable = dict(law, delay_s=6.0)
    assert stability.rightmost_root(0.05, 6.0, w0, 0.001).real > 0
    (line,) = _scenario(crane=crane, controller=unstable).advice
    assert "UNSTABLE" in line


def _uniform(table, step):
    """``table`` interpolated onto frequencies ``step`` rad/s apart."""
    omega = np.arange(0.2, 3.1, step)
    rao = np.empty((6, omega.size, table.heading.size), dtype=complex)
    for d in range(6):
        for j in range(table.heading.size):
            rao[d, :, j] = np.interp(omega, table.omega, table.rao[d, :, j])
    return replace(table, name=f"{table.name}_every_{step:g}", omega=omega, rao=rao)


def _pm_half_power_points(table, tp):
    """The table's frequencies inside Pierson-Moskowitz's half-power band, the band solved by
    root finding on its closed form S ~ w^-5 exp(-5/4 (wp / w)^4)."""
    wp = 2 * math.pi / tp

    def shape(w):
        return w**-5 * math.exp(-1.25 * (wp / w) ** 4)

    lo = brentq(lambda w: shape(w) - shape(wp) / 2, 0.5 * wp, wp)
    hi = brentq(lambda w: shape(w) - shape(wp) / 2, wp, 3 * wp)
    return int(np.count_nonzero((table.omega >= lo) & (table.omega <= hi)))


def test_a_sea_the_rao_table_cannot_resolve_is_named_with_the_periods_it_can():
    """A table 0.1 rad/s apart resolves Pierson-Moskowitz's wide peak at short periods (6 s:
    the band is 0.6 rad/s wide) but not at long ones (20 s: 0.18 rad/s)."""
    table = _uniform(seas.builtin("tacs1_proxy"), 0.1)
    assert _pm_half_power_points(table, 6.0) >= advice.MIN_RAO_POINTS_IN_PEAK
    inside = _pm_half_power_points(table, 20.0)
    assert inside < advice.MIN_RAO_POINTS_IN_PEAK
    pm = "pierson_moskowitz"
    assert advice.rao_resolution(table, pm, 1.0, [6.0], "sea.tp_s") == []
    (line,) = advice.rao_resolution(table, pm, 1.0, [6.0, 20.0], "grid.tp_s")
    assert line.startswith("grid.tp_s = 20 s") and f"holds {inside} of its frequencies" in line
    lo, hi = advice.resolved_tp_range(table, pm, 1.0)
    assert f"it resolves Tp {lo:g}-{hi:g} s" in line
    assert _pm_half_power_points(table, hi) >= 3 > _pm_half_power_points(table, hi + 0.1)
    # the package's table (0.001 rad/s apart) resolves every period of a study
    full = seas.builtin("tacs1_proxy")
    assert advice.rao_resolution(full, "jonswap", 3.3, [6.0, 10.0, 16.0], "grid.tp_s") == []


def test_a_sea_beyond_the_steepness_bound():
    """DNV-RP-H103: T_z >= 8.9 sqrt(Hs / g); at Tp 8 s, T_z = 8 / 1.4077 s."""
    tz = 8.0 / pm_tp_over_tz()
    top = 9.81 * (tz / 8.9) ** 2
    assert float(steepness_limit_hs(8.0)) == pytest.approx(top, rel=1e-3)
    assert advice.steepness(0.99 * top, 8.0, "sea") == []
    (line,) = advice.steepness(15.0, 8.0, "sea")
    assert f"Hs <= {top:.3g} m" in line
    steep = _scenario(sea=dict(SEA, hs_m=15.0, tp_s=8.0))
    assert any("steeper than DNV-RP-H103" in a for a in steep.advice)
    (line,) = _scenario(sea=dict(SEA, tp_s=30.0)).advice
    assert line.startswith("sea: Tp 30 s is longer than the seas of any scatter table")


# the operability tests' small study, its periods widened to the North Atlantic's
SMALL = OPERABILITY_SMALL.replace(
    "{from_s: 7.5, to_s: 10, step_s: 2.5}", "{from_s: 5, to_s: 17, step_s: 6}"
)


def _study(text):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        study = parse_study(yaml.safe_load(text), "")
    return study, [str(w.message) for w in caught if w.category is CranedrakeWarning]


def test_a_study_grid_that_misses_the_table_s_time():
    """The share is the North Atlantic's occurrence (Bales's bins spread over their periods)
    at periods outside the grid, summed here from the spread table."""
    study, lines = _study(SMALL)
    assert lines == []
    narrow, lines = _study(
        SMALL.replace("{from_s: 5, to_s: 17, step_s: 6}", "{from_s: 7, to_s: 10, step_s: 3}")
    )
    cells = seas.sea_tables.spread(narrow.sea_table)
    outside = (cells.tp < 7.0) | (cells.tp > 10.0)
    share = 100 * cells.occurrence_pct[outside].sum() / cells.occurrence_pct.sum()
    (line,) = lines
    assert line.startswith(f"grid.tp_s: {share:.0f} % of the north_atlantic")
    _, lines = _study(SMALL.replace("damping_per_s: 0.001", "damping_per_s: 0.0"))
    assert any(line.startswith("crane.damping_per_s is 0") for line in lines)
    _, lines = _study(SMALL.replace("delay_s: 2.5}", "delay_s: 6.0}"))
    assert any("controller thesis:" in line and "UNSTABLE" in line for line in lines)


def test_shipped_sea_files_earn_no_warning():
    for path in sorted((ROOT / "scenarios").glob("tacs_*.yaml")):
        with warnings.catch_warnings():
            warnings.simplefilter("error", CranedrakeWarning)
            load_scenario(path)


def test_the_command_prints_each_warning_on_one_line(tmp_path):
    path = tmp_path / "s15.yaml"
    path.write_text(
        "name: s15\ncrane: {preset: tacs1, cable_length_m: 15}\n"
        "sea: {hs_m: 1.0, tp_s: 9, heading_deg: 90, components: 20}\n"
        "controller: {type: delayed_feedback, gain: 0.05, delay_s: 2.5}\n"
        "horizon_s: 2\noutputs: {csv: false, npz: false, figures: false}\n"
    )
    done = subprocess.run(
        [sys.executable, "-m", "cranedrake.cli", "simulate", str(path), "--out", str(tmp_path)],
        capture_output=True,
        text=True,
        check=True,
    )
    lines = [line for line in done.stderr.splitlines() if line.startswith("cranedrake: warning")]
    assert len(lines) == 2
    assert "damping_per_s is 0" in lines[0] and "delay_s: 2.07" in lines[1]
