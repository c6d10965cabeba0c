"""Run a scenario file: the time series (CSV, NPZ), a figure and a short summary."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from .builders import build_crane_diagram, build_scale_experiment
from .figures._common import plot_cable_and_boom, plt
from .metrics import peak, reduction_pct
from .record import RunRecord
from .scenario import Scenario


def run_once(scenario: Scenario, progress=None) -> RunRecord:
    """Simulate a scenario; returns its ``RunRecord``."""
    if scenario.platform:
        handles = build_scale_experiment(scenario.crane, scenario.motion, scenario.feedback,
                                         scenario.sensors)
        return handles.simulate(scenario.horizon, theta0=scenario.theta0, progress=progress)
    handles = build_crane_diagram(scenario.crane, scenario.motion, scenario.feedback,
                                  scenario.boom)
    return handles.simulate(scenario.horizon, theta0=scenario.theta0, progress=progress)


def summarize(run: RunRecord, reference: RunRecord | None) -> dict:
    """The run's statistics (``RunRecord.summary``) and, against the uncontrolled
    ``reference``, its peak and the reduction."""
    summary = run.summary()
    if reference is not None:
        summary["uncontrolled_peak_cable_angle_rad"] = peak(reference.theta)
        summary["peak_reduction_pct"] = reduction_pct(peak(reference.theta), peak(run.theta))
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
    summary = summarize(series, reference)
    stem = out / scenario.name
    if scenario.outputs.csv:
        series.to_csv(f"{stem}.csv")
    if scenario.outputs.npz:
        extra = {} if reference is None else reference.arrays("uncontrolled.")
        np.savez_compressed(f"{stem}.npz", **series.arrays(), **extra)
    if scenario.outputs.figures:
        _plot(scenario, series, reference, f"{stem}.png")
    Path(f"{stem}_summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    return summary


def _plot(scenario, series, reference, path):
    label = "controlled" if scenario.feedback else "uncontrolled"
    fig = plot_cable_and_boom(series, reference, f"{scenario.name} ({scenario.source})", label)
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
