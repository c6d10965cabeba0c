"""End to end: `cranedrake reproduce` writes the figures and the summaries, and the numbers
land where the physics puts them (issue #2's ranges)."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from conftest import (
    READABLE_PX,
    chromium,
    fixed_boom_cable_angle,
    open_in_chromium,
    shown_text_px,
)

from cranedrake import params
from cranedrake.cli import main
from cranedrake.lanes.reference_loop import controlled_crane
from cranedrake.metrics import peak, reduction_pct, settling

ROOT = Path(__file__).resolve().parents[1]
SIMULATED = (
    "fig3_2",
    "fig4_7",
    "fig4_9",
    "fig6_3",
    "fig6_4",
    "fig6_5",
    "fig6_6",
    "fig6_7",
    "sensor_study",
    "seas",
    "crane3d",
)
REQUIRED = {
    "fig2_3": ["max_tilt_at_home_plunge_deg_Rb_0.667"],
    "fig3_2": ["max_error_rad"],
    "fig4_6": ["damping_ratio"],
    "fig4_7": ["overshoot_pct"],
    "fig4_9": ["max_tracking_error_rad"],
    "fig5_2": ["first_boundary_tau_over_T"],
    "fig5_3": ["best_tau_over_T", "max_damping_per_s"],
    "linear_crosscheck": ["order_scale", "pid_shift_real_tacs"],
    "fig6_3": ["peak_resonant_rad", "peak_detuned_rad", "detuned_reduction_pct"],
    "fig6_5": [
        "peak_uncontrolled_rad",
        "peak_controlled_rad",
        "peak_reduction_pct",
        "boom_relative_pp_rad",
    ],
    "fig6_7": ["settle_periods_tacs", "settle_periods_scale"],
    "fig6_4": ["peak_resonant_rad", "peak_detuned_rad"],
    "fig6_6": ["peak_controlled_rad", "boom_pp_rad"],
    "sensor_study": ["steady_amplitude_ideal_rad", "steady_amplitude_all_rad"],
    "seas": [
        "hs_recovered_rel_err",
        "tacs_proxy_roll_period_s",
        "sway_rao_consistency_median_rel_err",
        "linear_vs_nonlinear_rel_diff",
        "ss4_significant_swing_uncontrolled_deg",
        "ss4_significant_swing_controlled_deg",
    ],
    "crane3d": [
        "planar_reduction_max_diff_rad",
        "mbp_max_rel_err",
        "inplane_reduction_pct",
        "outplane_reduction_pct",
        "slew_residual_swing_uncontrolled_rad",
        "slew_residual_swing_controlled_rad",
        "linear_plane_coupling",
        "slew_crosscheck_max_root_err_per_s",
    ],
    "experiment_model": [
        "peak_controlled_rad",
        "peak_controlled_sd_rad",
        "boom_pp_rad",
        "boom_pp_steady_rad",
        "map_cases",
        "map_reproducing_cases",
        "study_faster_tilt_sensor_peak_rad",
        "study_better_motor_peak_rad",
        "study_finer_encoders_peak_rad",
    ],
    "computed_torque": [
        "tacs_peak_reduction_pct",
        "tacs_peak_reduction_pct_pid",
        "scale_noisy_peak_rad",
        "scale_noisy_peak_rad_pid",
        "sensor_sweep_better_fraction",
        "sensor_sweep_better_from_noise_deg",
    ],
    "operability": [
        "pct_uncontrolled_5deg",
        "pct_thesis_gains_5deg",
        "pct_designed_5deg",
        "limiting_hs_tp10_uncontrolled_m",
        "limiting_hs_tp10_designed_m",
        "linear_vs_nonlinear_rel_diff",
        "study_wall_s",
        "stationary_ratio_uncontrolled",
        "scatter_vs_bins_pct_diff",
        "spread_outside_grid_pct",
        "design_vs_check_limit_rel_diff",
        "design_within_check_step_pct",
    ],
    "hull": [
        "box_heave_long_wave",
        "box_roll_period_rel_err",
        "haskind_rel_err",
        "s175_like_heave_median_rel_diff",
        "tacs_bem_roll_period_s",
        "tacs_bem_pct_5deg_thesis",
        "tacs_proxy_pct_5deg_thesis",
    ],
    "landing": [
        "drop_test_rel_err",
        "reduced_vs_mbp_impact_rel_diff",
        "reduced_vs_mbp_peak_tension_rel_diff",
    ],
    "realtime": [
        "rate_achieved",
        "latency_ms",
        "jitter_p99_ms",
        "hil_vs_diagram_peak_rel_diff",
        "watchdog_hold_after_s",
    ],
}


@pytest.fixture(scope="module")
def reproduced(tmp_path_factory):
    out = tmp_path_factory.mktemp("results")
    assert main(["reproduce", "--out", str(out), "--jobs", "2"]) == 0
    return out, json.loads((out / "summary.json").read_text())


def test_summary_has_every_key_and_horizon(reproduced):
    out, summary = reproduced
    # its outputs fit a laptop's scratch folder: the CSVs every 0.1 s, the NPZs at full rate
    total = sum(p.stat().st_size for p in out.rglob("*") if p.is_file())
    assert total < 100e6, f"reproduce wrote {total / 1e6:.0f} MB"
    for figure, keys in REQUIRED.items():
        for key in keys + (["horizon_s"] if figure in SIMULATED else []):
            assert isinstance(summary[figure][key], float), (figure, key)
        if figure.startswith("fig"):
            assert (out / f"{figure}.png").stat().st_size > 10_000
            assert (out / f"{figure}.npz").exists()
    from cranedrake.figures import FIGURES

    wall = summary["wall_s"]  # each entry's wall time and the total
    assert set(wall) == set(FIGURES) | {"total"}
    entries = [v for name, v in wall.items() if name != "total"]
    # Two workers: the whole run lasts at least its longest entry and at least half of them all.
    assert all(v > 0 for v in entries)
    assert wall["total"] >= max(max(entries), sum(entries) / 2) - 1.0
    for key in ("impact_velocity_mpm_m_s", "rehit_probability", "snap_load_factor"):
        for mode in ("naive", "routine", "routine_ahc"):
            for state in ("ss3", "ss4"):
                assert isinstance(summary["landing"][key][mode][state], float), (key, mode)
    for key in ("pct_transfer", "pct_transfer_5deg"):
        assert set(summary["landing"][key]) == {"naive", "routine", "routine_ahc"}
    assert summary["landing"]["drop_test_rel_err"] < 1e-3  # the contact's energy balance
    assert summary["landing"]["reduced_vs_mbp_impact_rel_diff"] < 1e-3
    table = (out / "summary.md").read_text()
    assert "| fig6_5 | peak_reduction_pct | 98.8 |" in table
    assert (out / "animation_crane3d_controlled.html").stat().st_size > 100_000
    assert (out / "crane3d.png").exists() and (out / "crane3d_slew_chart.png").exists()
    report = (out / "report.html").read_text()
    for picture in ("experiment_calibration_map.png", "computed_torque_sensor_quality.png"):
        assert (out / picture).stat().st_size > 10_000 and f'src="{picture}"' in report


def test_figures_agree_with_independent_computations(reproduced):
    """The headline numbers against computations that share no wiring with the diagrams:
    SciPy's DOP853 on eq 5.3 written out in the test (Fig 6.3 and the uncontrolled run of Fig
    6.5), the plain loop of ``cranedrake.lanes.reference_loop`` (no Drake) (the controlled runs of
    Figs 6.5
    and 6.7), and the closed-form step response of eq 4.20 (Fig 4.7). A 1 % error in a model
    breaks each of these tolerances."""
    _, s = reproduced
    crane = params.tacs1()
    t = np.arange(0.0, 600.0 + 1e-9, 0.01)
    resonant = peak(fixed_boom_cable_angle(crane, params.tacs1_resonant_motion(crane), t))
    detuned = peak(fixed_boom_cable_angle(crane, params.tacs1_resonant_motion(crane, 0.15), t))
    assert s["fig6_3"]["peak_resonant_rad"] == pytest.approx(resonant, rel=1e-4)
    assert s["fig6_3"]["peak_detuned_rad"] == pytest.approx(detuned, rel=1e-4)
    assert s["fig6_3"]["detuned_reduction_pct"] == pytest.approx(
        reduction_pct(resonant, detuned), abs=0.01
    )
    assert s["fig6_5"]["peak_uncontrolled_rad"] == pytest.approx(resonant, rel=1e-4)

    motion = params.tacs1_resonant_motion(crane)
    _, theta, beta = controlled_crane(crane, motion, params.TACS_CONTROL, 600.0)
    assert s["fig6_5"]["peak_controlled_rad"] == pytest.approx(peak(theta), rel=1e-4)
    assert s["fig6_5"]["boom_relative_pp_rad"] == pytest.approx(np.ptp(beta), rel=1e-4)
    assert s["fig6_5"]["peak_reduction_pct"] == pytest.approx(
        reduction_pct(resonant, peak(theta)), abs=0.01
    )

    scale = params.scale_model()
    t7, theta7, _ = controlled_crane(
        scale, params.scale_model_resonant_motion(), params.SCALE_CONTROL, 60.0, theta0=0.3
    )
    expected = settling(t7, theta7, scale.cargo.period)["settle_periods"]
    # The settling time is read off the sampled envelope: equal within a few samples.
    assert s["fig6_7"]["settle_periods_scale"] == pytest.approx(
        expected, abs=3 * params.SCALE_CONTROL.sample_period / scale.cargo.period
    )

    # Eq 4.20: K (s + a) / (s^2 + 2 sigma s + wn^2) with K a = wn^2; its unit step response is
    # y = 1 - e^(-sigma t) cos(wd t) + (K - sigma) / wd e^(-sigma t) sin(wd t).
    drive, m = params.PLATFORM_DRIVE, params.PLATFORM_DRIVE.motor
    ri = m.resistance * m.inertia
    gain = drive.kd * drive.amplifier_gain * m.torque_constant / ri
    sigma = (m.torque_constant * m.back_emf_constant / ri + gain) / 2
    wn2 = gain * drive.kp / drive.kd
    wd = np.sqrt(wn2 - sigma**2)
    tt = np.linspace(0.0, 0.25, 2_000_001)
    y = 1 - np.exp(-sigma * tt) * (np.cos(wd * tt) - (gain - sigma) / wd * np.sin(wd * tt))
    assert s["fig4_7"]["overshoot_pct"] == pytest.approx(100 * (y.max() - 1), rel=1e-4)

    # Figs 5.2, 5.3: first loss of stability near T/2, best delay near T/4 for k = 0.5.
    assert 0.45 < s["fig5_2"]["first_boundary_tau_over_T"] < 0.55
    assert 0.2 < s["fig5_3"]["best_tau_over_T"] < 0.35
    assert s["fig5_3"]["max_damping_per_s"] > 0
    assert 0.8 < s["linear_crosscheck"]["order_scale"] < 1.2
    # Chapters 3-4: perturbation error of fourth order; poles near 45 deg; the platform tracks
    # within a degree.
    assert s["fig3_2"]["max_error_rad"] < 1e-4
    assert 0.6 < s["fig4_6"]["damping_ratio"] < 0.75
    assert 0 < s["fig4_9"]["max_tracking_error_rad"] < 0.02
    # Figs 6.4, 6.6: the uncontrolled swing grows large; detuning bounds it; the control
    # holds it small; realistic sensors do worse than ideal ones. fig6_4.strike_time_s is
    # null when the cargo does not strike within the horizon (the boom's luff angle decides).
    assert "strike_time_s" in s["fig6_4"]
    assert s["fig6_4"]["peak_resonant_rad"] > 2 * s["fig6_4"]["peak_detuned_rad"]
    assert s["fig6_4"]["strike_time_luff60_s"] is not None
    assert s["fig6_6"]["peak_controlled_rad"] < 0.1 * s["fig6_6"]["peak_uncontrolled_rad"]
    study = s["sensor_study"]
    assert study["steady_amplitude_all_rad"] > study["steady_amplitude_ideal_rad"]
    # The T-ACS gains damp slowly (linear damping ratio ~0.026): many more periods.
    assert s["fig6_7"]["settle_periods_tacs"] > s["fig6_7"]["settle_periods_scale"]
    # Beyond the thesis (issue 11's checks): the sea, the ship and the linear companion.
    seas = s["seas"]
    assert seas["hs_recovered_rel_err"] < 0.02
    assert seas["tacs_proxy_roll_period_s"] == pytest.approx(9.4, abs=0.1)
    assert seas["sway_rao_consistency_median_rel_err"] < 0.01
    assert seas["linear_vs_nonlinear_rel_diff"] < 0.10
    # The 3-D crane (issue 12): reductions, cross-checks, control of both planes.
    c3 = s["crane3d"]
    assert c3["planar_reduction_max_diff_rad"] < 1e-9
    assert c3["mbp_max_rel_err"] < 1e-9
    assert c3["linear_plane_coupling"] < 1e-12
    assert c3["held_boom_outplane_growth_per_s"] < 0 < c3["held_boom_inplane_growth_per_s"]
    assert c3["slew_crosscheck_max_root_err_per_s"] < 5e-4  # the servos' compliance, 1 / pole^2
    assert c3["slew_chart_agreement_pct"] > 90
    assert c3["inplane_reduction_pct"] > 90 and c3["outplane_reduction_pct"] > 90
    # The luff law alone leaves the out-of-plane swing large.
    assert (
        c3["resonant_luff_law_outplane_peak_rad"]
        > 10 * c3["resonant_luff_and_slew_laws_outplane_peak_rad"]
    )
    assert c3["slew_final_swing_controlled_rad"] < 0.5 * c3["slew_final_swing_uncontrolled_rad"]
    assert c3["hoist_peak_swing_after_rad"] < 2 * c3["hoist_peak_swing_before_rad"]


def test_cli_usage_errors_are_one_line(tmp_path, capsys):
    assert main(["reproduce", "--out", str(tmp_path), "--only", "fig9_9"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("cranedrake: error: unknown figure") and err.count("\n") == 1
    help_text = subprocess.run(
        [sys.executable, "-m", "cranedrake.cli", "reproduce", "--help"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    assert "--out" in help_text


def test_ci_runs_the_readme_test_command():
    readme = (ROOT / "README.md").read_text().splitlines()
    commands = [line for line in readme[:6] if line.startswith("python3 -m venv")]
    assert len(commands) == 2 and "cranedrake reproduce" in commands[0]
    assert commands[1] in (ROOT / ".ci" / "run").read_text().splitlines()


@pytest.mark.skipif(
    chromium() is None,
    reason="headless Chromium is not installed (.ci/run installs Debian's "
    "chromium when it can); the report and animations are not opened",
)
def test_report_and_animations_load_in_headless_chromium(reproduced, tmp_path):
    out, _ = reproduced
    report = out / "report.html"
    dom, errors = open_in_chromium(report.as_uri(), tmp_path / "report")
    assert errors == []
    assert "cranedrake: the thesis reproduced" in dom
    for figure in ("fig5_3.png", "fig6_5.png", "fig6_6.png", "diagram_crane"):
        assert figure in dom
    for name in ("animation_tacs_controlled.html", "animation_tacs_uncontrolled.html"):
        assert name in dom
        page, errors = open_in_chromium((out / name).as_uri(), tmp_path / name)
        assert errors == []
        assert "<canvas" in page  # three.js drew the scene
    # every figure's smallest text readable at the reports' width (the calibration map's
    # labels were 4 px once), in the reproduce report and its study's operability report
    for page in (report, out / "operability" / "operability.html"):
        shown = shown_text_px(page, tmp_path / f"measure_{page.stem}")
        assert len(shown) >= 10
        small = {src: round(px, 1) for src, px in shown.items() if not px >= READABLE_PX}
        assert small == {}, f"{page.name}: text under {READABLE_PX} px"


def test_the_hull_entry_meets_its_checks(reproduced):
    """The hull's checks against independent results, as the issue bounds them; the T-ACS
    hull's roll period from Table 6.1's GM; its operability no higher than the proxy's (it
    rolls more: docs/hull.md)."""
    out, summary = reproduced
    h = summary["hull"]
    assert abs(h["box_heave_long_wave"] - 1.0) < 0.01
    assert h["box_roll_period_rel_err"] < 0.02 and h["haskind_rel_err"] < 0.02
    assert 9.5 < h["tacs_bem_roll_period_s"] < 12.0
    assert h["tacs_bem_roll_rao_peak_deg_per_m"] > h["tacs_proxy_roll_rao_peak_deg_per_m"]
    assert h["tacs_bem_pct_5deg_thesis"] <= h["tacs_proxy_pct_5deg_thesis"]
    assert (out / "hull_tacs1_bem_rao.png").stat().st_size > 10_000


def test_the_control_entry_judges_the_controllers_against_the_optimal_bound(reproduced):
    """control.*: every controller's 5 deg operability and the best of them; none above the
    optimal (Wiener) bound for the drive, which grows with the drive's rate; the sea-state-4
    swings, controlled below uncontrolled at both headings; the luff rate sea state 5 needs
    above sea state 4's, both beyond the T-ACS drive's 0.05 rad/s; the cable-angle observer
    on the scale model's calibrated sensors."""
    _, summary = reproduced
    ctl = summary["control"]
    pct = ctl["pct_5deg"]
    names = ("uncontrolled", "thesis", "inertial", "designed")
    assert set(pct) == set(names) | {"best", "optimal", "optimal_bound"}
    assert pct["best"] == max(pct[n] for n in names[1:])
    assert all(pct[n] <= pct["optimal_bound"] for n in names)
    # the causal optimum (LQG) sits under the non-causal bound and over every law
    assert pct["optimal"] <= pct["optimal_bound"] + 1e-9
    assert all(pct[n] <= pct["optimal"] for n in names)
    by_rate = [ctl["optimal_bound_pct_5deg_by_luff_rate"][k] for k in ("0.05", "0.1", "0.2")]
    assert by_rate[0] == pct["optimal_bound"] and by_rate[0] < by_rate[1] < by_rate[2]
    for heading in ("beam", "quartering"):
        swing = ctl["ss4_sig_swing_deg"][heading]
        assert set(swing) == set(names)
        for n in ("thesis", "inertial"):
            assert swing[n] < swing["uncontrolled"]
    need = ctl["required_luff_rate_rad_s"]
    assert 0.05 < need["ss4"] < need["ss5"]
    # The observer on the calibrated scale sensors: the raw runs are the calibration's (its
    # peak 0.080 rad), and the observer at least halves them (the goal).
    assert ctl["scale_raw_peak_rad"] == pytest.approx(0.080, abs=0.01)
    assert ctl["scale_observer_peak_rad"] <= 0.5 * ctl["scale_raw_peak_rad"]
    # the drives' rate limiters: no run commands past a limit, and the limits are reached
    assert 0.9 < ctl["max_commanded_rate_over_limit"] <= 1.0 + 1e-9


def test_the_operability_entry_writes_the_study_s_report(reproduced):
    out, summary = reproduced
    ops = summary["operability"]
    assert (out / "operability" / "operability.html").stat().st_size > 1000
    assert (out / "operability" / "limiting_hs_curves_5deg.png").stat().st_size > 10_000
    for key in ("pct_uncontrolled_5deg", "pct_thesis_gains_5deg", "pct_designed_5deg"):
        assert 0.0 <= ops[key] <= 100.0
    assert ops["runs"] == 4 * 3 * 3 * 2 * 9  # controllers, headings, Tp, seeds, Hs
    assert ops["linear_vs_nonlinear_rel_diff"] < 0.10  # the bound at small Hs
    # The 3 h extreme's figures: every controller, all headings and each heading.
    names = ("uncontrolled", "thesis", "inertial", "designed")
    assert set(ops["pct_5deg_3h"]) == set(names)
    assert ops["pct_5deg_3h"]["uncontrolled"] == ops["pct_uncontrolled_5deg"]
    assert set(ops["pct_5deg_3h_by_heading"]) == {"0", "90", "180"}
    for by in ops["pct_5deg_3h_by_heading"].values():
        assert set(by) == set(names) and all(0.0 <= v <= 100.0 for v in by.values())
    # Time-domain over spectral, the median over the cells run (a figure to report: with 200
    # components a realisation resolves the 1e-3 rad/s resonance only by chance, so its
    # variance is skewed and the median sits below the mean; the mean's agreement within the
    # seeds' sampling error is tests/test_stationary.py's).
    assert 0.0 < ops["stationary_ratio_uncontrolled"] < 1.5
    # The weather windows of every controller over the package's hindcast: a window that
    # opens at once opens within a day, so p_start <= p_within_24h, both probabilities.
    assert set(ops["windows_5deg"]) == set(names)
    for w in ops["windows_5deg"].values():
        assert 0.0 <= w["p_start"] <= w["p_within_24h"] <= 1.0 and w["mean_wait_h"] >= 0.0
    assert 0.0 <= ops["design_within_check_step_pct"] <= 100.0
    # counts (whole numbers): the stationary start's early strikes, those that could decide
    assert 0 <= ops["early_strikes_below_limit"] <= ops["stationary_start_early_strikes"]
    assert isinstance(ops["stationary_start_early_strikes"], int)


def test_the_experiment_model_reproduces_fig_6_6_both_ways(reproduced):
    """experiment_model.*: the calibrated model and the friction family each within 30 % of
    Fig 6.6's peak (0.10 rad) and boom peak-to-peak (0.14 rad); a better motor moves them in
    opposite directions. A mutation of the calibrated tilt noise (0.1 -> 0.03 deg: peak
    0.041 rad) fails the first."""
    _, summary = reproduced
    e = summary["experiment_model"]
    for swing, pp in (
        (e["peak_controlled_rad"], e["boom_pp_rad"]),
        (e["friction_family_peak_rad"], e["friction_family_boom_pp_rad"]),
    ):
        assert abs(swing / 0.10 - 1) <= 0.30 and abs(pp / 0.14 - 1) <= 0.30
    assert e["better_motor_sensor_family_peak_rad"] > e["peak_controlled_rad"]
    assert e["better_motor_friction_family_peak_rad"] < e["friction_family_peak_rad"]
