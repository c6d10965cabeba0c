"""Run a scenario file: the time series (CSV, NPZ), a figure and a short summary.

The run's files (``<name>.csv``, ``<name>.npz``, ``<name>.png``, ``<name>_summary.json``, and
on request ``<name>_animation.html``, a Meshcat animation) are
written into a staging folder and moved into the output folder together when the run is done
(``outputs.staged``): an interrupted or failed run leaves the previous files as they were, and
a file the scenario no longer asks for (``outputs: {csv: false}``) is removed with the rest of
the old set, so that old and new never mix.
"""

from __future__ import annotations

import json

import numpy as np

from cranedrake.builders import build_crane_diagram, build_scale_experiment
from cranedrake.builders.crane3d import build_crane3d_diagram
from cranedrake.figures._common import plt
from cranedrake.files.outputs import save_npz, save_png, staged, write_text
from cranedrake.files.record import RunRecord
from cranedrake.files.report import crane3d_animation, crane_animation, landing_animation
from cranedrake.files.scenario import Scenario
from cranedrake.metrics import peak, reduction_pct, significant
from cranedrake.seas.ship_motion import MotionComponents, significant_motion


def run_once(scenario: Scenario, progress=None) -> RunRecord:
    """Simulate a scenario; returns its ``RunRecord`` (which stops at a strike)."""
    if scenario.crane3d is not None:
        handles = build_crane3d_diagram(
            scenario.crane3d,
            scenario.motion,
            scenario.swing,
            scenario.operator,
            mru=scenario.mru,
            wind=scenario.wind,
        )
        return handles.simulate(
            scenario.horizon, theta0=scenario.theta0, phi0=scenario.phi0, progress=progress
        )
    if scenario.platform:
        handles = build_scale_experiment(
            scenario.crane,
            scenario.motion,
            scenario.feedback,
            scenario.sensors,
            drive=scenario.boom.value,
            observer=scenario.observer,
        )
        return handles.simulate(scenario.horizon, theta0=scenario.theta0, progress=progress)
    handles = build_crane_diagram(
        scenario.crane, scenario.motion, scenario.feedback, scenario.boom, mru=scenario.mru
    )
    return handles.simulate(scenario.horizon, theta0=scenario.theta0, progress=progress)


def summarize(run: RunRecord, reference: RunRecord | None, statistics_from: float = 0.0) -> dict:
    """The run's statistics (``RunRecord.summary``) over t >= ``statistics_from`` and, against
    the uncontrolled ``reference`` over the same window, its peak and the reduction (null,
    with a note, when the uncontrolled cargo does not swing: a calm sea, a release test)."""
    summary = run.summary(statistics_from)
    if reference is not None:
        w = reference.window(statistics_from)
        ref_peak = peak(reference.theta[w])
        summary["uncontrolled_peak_cable_angle_rad"] = ref_peak
        summary["uncontrolled_significant_cable_angle_rad"] = significant(reference.theta[w])
        summary["uncontrolled_min_boom_clearance_m"] = reference.events["min_boom_clearance_m"]
        if reference.strike_time is not None:
            summary["uncontrolled_strike_time_s"] = float(reference.strike_time)
        if ref_peak > 0:
            summary["peak_reduction_pct"] = reduction_pct(ref_peak, summary["peak_cable_angle_rad"])
        else:
            summary["peak_reduction_pct"] = None
            summary["peak_reduction_note"] = (
                "the uncontrolled cargo does not swing: no reduction to report"
            )
    return summary


def files_of(name: str) -> tuple[str, ...]:
    """The names of a scenario run's set of files."""
    return (
        f"{name}.csv",
        f"{name}.npz",
        f"{name}.png",
        f"{name}_sea.png",
        f"{name}_summary.json",
        f"{name}_animation.html",
    )


def run_scenario(scenario: Scenario, out="results", progress=None, echo=print) -> dict:
    """Run the scenario (and, if controlled, the same scenario uncontrolled for the
    reduction); write its set of files into ``out`` together (see the module docstring).
    Returns the summary; ``summary["files"]`` lists the files written."""
    if scenario.landing is not None:
        return _run_landing(scenario, out, echo)
    series = run_once(scenario, progress)
    reference = None
    if scenario.feedback is not None or scenario.swing is not None:
        echo(f"{scenario.name}: the same scenario uncontrolled, for the reduction")
        reference = run_once(scenario.uncontrolled(), progress)
    summary = summarize(series, reference, scenario.statistics_from)
    if isinstance(scenario.motion, MotionComponents):  # a sea state: the motion at the crane
        unit = {
            "surge": "m",
            "sway": "m",
            "heave": "m",
            "roll": "rad",
            "pitch": "rad",
            "yaw": "rad",
        }
        summary["ship_motion_significant"] = {
            f"{dof}_{unit[dof]}": value
            for dof, value in significant_motion(scenario.motion).items()
        }
    with staged(out, replaces=files_of(scenario.name)) as stage:
        stem = stage.path / scenario.name
        if scenario.outputs.csv:
            series.to_csv(f"{stem}.csv", scenario.outputs.csv_period_s)
        if scenario.outputs.npz:
            extra = {} if reference is None else reference.arrays("uncontrolled.")
            save_npz(f"{stem}.npz", {**series.arrays(), **extra})
        if scenario.outputs.figures:
            _plot(scenario, series, reference, f"{stem}.png")
            if scenario.sea_state is not None:  # the sea page: the sea, the ship, the swing
                from cranedrake.files.plots import plot_sea

                fig = plot_sea(
                    scenario.sea_state,
                    scenario.motion,
                    scenario.crane,
                    series,
                    reference,
                    scenario.statistics_from,
                )
                save_png(f"{stem}_sea.png", fig, dpi=110)
                plt.close(fig)
        if scenario.outputs.animation:
            title = f"{scenario.name} ({scenario.source})"
            if scenario.crane3d is not None:
                crane3d_animation(series, scenario.crane3d, f"{stem}_animation.html", title=title)
            else:
                crane_animation(series, scenario.crane, f"{stem}_animation.html", title=title)
        write_text(f"{stem}_summary.json", json.dumps(summary, indent=2) + "\n")
    summary["files"] = stage.committed
    return summary


#: A landing's CSV columns: the record's rows, by name.
LANDING_COLUMNS = (
    ("x_m", "state", 0), ("y_m", "state", 1), ("vx_m_s", "state", 2), ("vy_m_s", "state", 3),
    ("paid_out_m", "state", 4), ("paid_out_rate_m_s", "state", 5),
    ("rope_tension_N", "loads", 0), ("deck_push_N", "loads", 1),
    ("gap_m", "gap", 0), ("gap_rate_m_s", "gap", 1),
)  # fmt: skip


def _landing_csv(rec, period: float) -> str:
    every = max(1, int(round(period / (rec.t[1] - rec.t[0])))) if rec.t.size > 1 else 1
    names = ["t_s"] + [c[0] for c in LANDING_COLUMNS] + ["phase", "winch_command_m_s"]
    cols = [rec.t] + [getattr(rec, k)[i] for _, k, i in LANDING_COLUMNS]
    cols += [rec.phase, rec.command]
    rows = np.column_stack(cols)[::every]
    lines = [",".join(names)] + [",".join(f"{v:.9g}" for v in row) for row in rows]
    return "\n".join(lines) + "\n"


def _run_landing(scenario: Scenario, out, echo) -> dict:
    """A landing scenario (``files.scenario_landing``): the landing and, unless it is the
    naive one, the naive landing in the same sea as its reference (with the swing law, the
    same landing with the boom held too, ``boom_held`` in the summary); the same set of
    files."""
    from dataclasses import replace

    from cranedrake.builders.landing import simulate_landing
    from cranedrake.files.plots import plot_landing
    from cranedrake.units import THESIS_GRAVITY

    s = scenario.landing

    def run(routine, swing=s.swing):
        return simulate_landing(
            s.sea, s.crane_table, s.lighter_table, scenario.horizon, s.scene, s.container,
            s.hoist, routine, swing=swing, wind=s.wind, drag=s.drag,
        )  # fmt: skip

    rec = run(s.routine)
    reference = None
    if s.routine.mode != "naive":
        echo(f"{scenario.name}: the naive landing in the same sea, for comparison")
        reference = run(replace(s.routine, mode="naive"))
    summary = {
        "name": scenario.name,
        "horizon_s": scenario.horizon,
        "mode": s.routine.mode,
        "swing_law": s.swing is not None,
        "landing": rec.metrics,
    }
    if reference is not None:
        summary["naive"] = reference.metrics
    if s.swing is not None:
        echo(f"{scenario.name}: the same landing with the boom held, for comparison")
        summary["boom_held"] = run(s.routine, swing=None).metrics
    with staged(out, replaces=files_of(scenario.name)) as stage:
        stem = stage.path / scenario.name
        if scenario.outputs.csv:
            write_text(f"{stem}.csv", _landing_csv(rec, scenario.outputs.csv_period_s))
        if scenario.outputs.npz:
            arrays = {"t": rec.t, "state": rec.state, "loads": rec.loads, "gap": rec.gap,
                      "phase": rec.phase, "command": rec.command}  # fmt: skip
            save_npz(f"{stem}.npz", arrays)
        if scenario.outputs.figures:
            fig = plot_landing(rec, reference, scenario.name, s.container.mass * THESIS_GRAVITY)
            save_png(f"{stem}.png", fig, dpi=110)
            plt.close(fig)
        if scenario.outputs.animation:
            title = f"{scenario.name} ({scenario.source})"
            landing_animation(rec, s, f"{stem}_animation.html", title=title)
        write_text(f"{stem}_summary.json", json.dumps(summary, indent=2) + "\n")
    summary["files"] = stage.committed
    return summary


def _plot(scenario, series, reference, path):
    """The run's response plot (``RunRecord.plot``), titled with the scenario's name."""
    label = "controlled" if scenario.feedback or scenario.swing else "uncontrolled"
    fig = series.plot(
        reference, title=scenario.name, label=label, statistics_from=scenario.statistics_from
    )
    save_png(path, fig, dpi=110)
    plt.close(fig)
