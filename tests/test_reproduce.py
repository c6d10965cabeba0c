"""End to end: `cranedrake reproduce` writes the figures and the summaries, and the numbers
land where the physics puts them (issue #2's ranges)."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from cranedrake.cli import main

ROOT = Path(__file__).resolve().parents[1]
SIMULATED = ("fig3_2", "fig4_7", "fig4_9", "fig6_3", "fig6_4", "fig6_5", "fig6_6", "fig6_7",
             "sensor_study")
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
    "fig6_5": ["peak_uncontrolled_rad", "peak_controlled_rad", "peak_reduction_pct",
               "boom_relative_pp_rad"],
    "fig6_7": ["settle_periods_tacs", "settle_periods_scale"],
    "fig6_4": ["peak_resonant_rad", "peak_detuned_rad"],
    "fig6_6": ["peak_controlled_rad", "boom_pp_rad"],
    "sensor_study": ["steady_amplitude_ideal_rad", "steady_amplitude_all_rad"],
}


@pytest.fixture(scope="module")
def reproduced(tmp_path_factory):
    out = tmp_path_factory.mktemp("results")
    assert main(["reproduce", "--out", str(out), "--jobs", "2"]) == 0
    return out, json.loads((out / "summary.json").read_text())


def test_summary_has_every_key_and_horizon(reproduced):
    out, summary = reproduced
    for figure, keys in REQUIRED.items():
        for key in keys + (["horizon_s"] if figure in SIMULATED else []):
            assert isinstance(summary[figure][key], float), (figure, key)
        if figure.startswith("fig"):
            assert (out / f"{figure}.png").stat().st_size > 10_000
            assert (out / f"{figure}.npz").exists()
    table = (out / "summary.md").read_text()
    assert "| fig6_5 | peak_reduction_pct | 98.8 |" in table


def test_numbers_land_in_the_expected_ranges(reproduced):
    _, s = reproduced
    assert 60 <= s["fig6_3"]["detuned_reduction_pct"] <= 92
    assert s["fig6_5"]["peak_reduction_pct"] >= 95
    assert 0.03 <= s["fig6_5"]["boom_relative_pp_rad"] <= 0.12
    assert s["fig6_7"]["settle_periods_scale"] <= 8
    # Figs 5.2, 5.3: first loss of stability near T/2, best delay near T/4 for k = 0.5.
    assert 0.45 < s["fig5_2"]["first_boundary_tau_over_T"] < 0.55
    assert 0.2 < s["fig5_3"]["best_tau_over_T"] < 0.35
    assert s["fig5_3"]["max_damping_per_s"] > 0
    assert 0.8 < s["linear_crosscheck"]["order_scale"] < 1.2
    # Chapters 3-4: perturbation error of fourth order; poles near 45 deg; a PD overshoot of
    # a few percent; the platform tracks within a degree.
    assert s["fig3_2"]["max_error_rad"] < 1e-4
    assert 0.6 < s["fig4_6"]["damping_ratio"] < 0.75
    assert 0 < s["fig4_7"]["overshoot_pct"] < 10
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


def test_cli_usage_errors_are_one_line(tmp_path, capsys):
    assert main(["reproduce", "--out", str(tmp_path), "--only", "fig9_9"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("cranedrake: error: unknown figure") and err.count("\n") == 1
    help_text = subprocess.run([sys.executable, "-m", "cranedrake.cli", "reproduce", "--help"],
                               capture_output=True, text=True, check=True).stdout
    assert "--out" in help_text


def test_ci_runs_the_readme_test_command():
    readme = (ROOT / "README.md").read_text().splitlines()
    commands = [line for line in readme[:6] if line.startswith("python3 -m venv")]
    assert len(commands) == 2 and "cranedrake reproduce" in commands[0]
    assert commands[1] in (ROOT / ".ci" / "run").read_text().splitlines()


def _chromium():
    import shutil

    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    return None


def _open_in_chromium(url: str, tmp_path) -> tuple[str, list[str]]:
    """Load a page in headless Chromium; returns (its DOM, its console errors)."""
    chromium = _chromium()
    proc = subprocess.run(
        [chromium, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
         "--no-first-run", "--disable-background-networking", "--disable-component-update",
         "--disable-sync", f"--user-data-dir={tmp_path}", "--enable-logging=stderr", "--v=0",
         "--virtual-time-budget=5000", "--dump-dom", url],
        capture_output=True, text=True, timeout=120)
    console = [line for line in proc.stderr.splitlines() if ":CONSOLE" in line]
    benign = ("GL Driver Message", "software WebGL has been deprecated")
    errors = [line for line in console
              if any(w in line for w in ("Uncaught", "Error", "Failed", "not defined"))
              and not any(b in line for b in benign)]
    return proc.stdout, errors


@pytest.mark.skipif(_chromium() is None,
                    reason="headless Chromium is not installed (.ci/run installs Debian's "
                           "chromium when it can); the report and animations are not opened")
def test_report_and_animations_load_in_headless_chromium(reproduced, tmp_path):
    out, _ = reproduced
    report = out / "report.html"
    dom, errors = _open_in_chromium(report.as_uri(), tmp_path / "report")
    assert errors == []
    assert "cranedrake: the thesis reproduced" in dom
    for figure in ("fig5_3.png", "fig6_5.png", "fig6_6.png", "diagram_crane"):
        assert figure in dom
    for name in ("animation_tacs_controlled.html", "animation_tacs_uncontrolled.html"):
        assert name in dom
        page, errors = _open_in_chromium((out / name).as_uri(), tmp_path / name)
        assert errors == []
        assert "<canvas" in page  # three.js drew the scene
