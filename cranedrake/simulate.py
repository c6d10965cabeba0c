"""Run a scenario file: the time series (CSV, NPZ), a figure and a short summary."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np

from .diagrams import build_crane_diagram, build_scale_experiment
from .metrics import peak, reduction_pct
from .scenario import Scenario


def run_once(scenario: Scenario, progress=None) -> dict:
    """Simulate a scenario; returns its time series as a dict of arrays (SI, rad)."""
    if scenario.platform:
        handles = build_scale_experiment(scenario.crane, scenario.motion, scenario.feedback,
                                         scenario.sensors)
        run = handles.simulate(scenario.horizon, theta0=scenario.theta0,
                               integrator="runge_kutta2", max_step=1e-3, progress=progress)
        a = run.arrays
        return {"t": run.t, "theta": a["cable"][0], "theta_dot": a["cable"][1],
                "beta": a["boom"][0], "beta_dot": a["boom"][1], "roll": a["deck_roll"][0],
                "heave": a["deck_heave"][0], "strike_time": run.strike_time}
    handles = build_crane_diagram(scenario.crane, scenario.motion, scenario.feedback,
                                  scenario.boom)
    run = handles.simulate(scenario.horizon, theta0=scenario.theta0, progress=progress)
    out = run.as_arrays()
    out["strike_time"] = None
    return out


def summarize(series: dict, reference: dict | None, horizon: float) -> dict:
    theta = series["theta"]
    summary = {
        "peak_cable_angle_rad": peak(theta),
        "rms_cable_angle_rad": float(np.sqrt(np.mean(theta**2))),
        "boom_travel_rad": float(np.ptp(series["beta"])),
        "boom_peak_rate_rad_s": peak(series["beta_dot"]),
        "horizon_s": float(horizon),
    }
    if series.get("strike_time") is not None:
        summary["strike_time_s"] = float(series["strike_time"])  # the run stopped there
    if reference is not None:
        summary["uncontrolled_peak_cable_angle_rad"] = peak(reference["theta"])
        summary["peak_reduction_pct"] = reduction_pct(peak(reference["theta"]), peak(theta))
    return summary


def run_scenario(scenario: Scenario, out="results", progress=None, echo=print) -> dict:
    """Run the scenario (and, if controlled, the same scenario uncontrolled for the
    reduction); write ``<name>.csv``, ``<name>.npz``, ``<name>.png`` and
    ``<name>_summary.json`` into ``out``. Returns the summary."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    series = run_once(scenario, progress)
    reference = None
    if scenario.feedback is not None:
        echo(f"{scenario.name}: the same scenario uncontrolled, for the reduction")
        reference = run_once(scenario.uncontrolled(), progress)
    summary = summarize(series, reference, scenario.horizon)
    stem = out / scenario.name
    arrays = {k: v for k, v in series.items() if isinstance(v, np.ndarray)}
    if scenario.outputs.csv:
        with open(f"{stem}.csv", "w", newline="") as f:
            writer = csv.writer(f)
            keys = list(arrays)
            writer.writerow(keys)
            writer.writerows(np.column_stack([arrays[k] for k in keys]).tolist())
    if scenario.outputs.npz:
        extra = {f"uncontrolled.{k}": v for k, v in (reference or {}).items()
                 if isinstance(v, np.ndarray)}
        np.savez_compressed(f"{stem}.npz", **arrays, **extra)
    if scenario.outputs.figures:
        _plot(scenario, series, reference, f"{stem}.png")
    Path(f"{stem}_summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    return summary


def _plot(scenario, series, reference, path):
    from types import SimpleNamespace

    from .figures._common import plot_cable_and_boom, plt

    label = "controlled" if scenario.feedback else "uncontrolled"
    fig = plot_cable_and_boom(SimpleNamespace(**series),
                              None if reference is None else SimpleNamespace(**reference),
                              f"{scenario.name} ({scenario.source})", label)
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
