"""The thesis's figures, each reproduced by a ``run(out) -> FigureResult`` function, and
``reproduce``, which runs them (in parallel) and writes ``summary.md`` and ``summary.json``."""

from __future__ import annotations

import json
import multiprocessing
import time
import warnings
from concurrent.futures import ProcessPoolExecutor, as_completed
from importlib import import_module
from pathlib import Path

from cranedrake.advice import show_as_line
from cranedrake.figures._common import FigureResult, Row
from cranedrake.files.outputs import staged, write_text
from cranedrake.files.report import write_report

#: Figure name -> module. Later chapters add theirs here.
FIGURES = {
    "fig5_2": "cranedrake.figures.fig5_2",
    "fig5_3": "cranedrake.figures.fig5_3",
    "linear_crosscheck": "cranedrake.figures.linear_crosscheck",
    "fig2_3": "cranedrake.figures.fig2_3",
    "fig3_2": "cranedrake.figures.fig3_2",
    "fig4_5_to_4_7": "cranedrake.figures.fig4_5_to_4_7",
    "fig4_9": "cranedrake.figures.fig4_9",
    "fig6_3": "cranedrake.figures.fig6_3",
    "fig6_5": "cranedrake.figures.fig6_5:entries",
    "fig6_7": "cranedrake.figures.fig6_7",
    "scale_experiment": "cranedrake.figures.scale_experiment",  # Figs 6.4, 6.6, sensor study
    "seas": "cranedrake.figures.seas_ss4",  # beyond the thesis: sea state 4 on tacs1_proxy
    # Beyond the thesis: the 3-D crane, two entries (they run in parallel) under "crane3d".
    "crane3d_checks": "cranedrake.figures.crane3d:checks",
    "crane3d_cases": "cranedrake.figures.crane3d:cases",
    # Beyond the thesis: which seas the crane can work in (cranedrake.operability).
    "operability": "cranedrake.figures.operability",
    # Beyond the thesis: the model that predicts the experiment; the computed-torque drive.
    "experiment_model": "cranedrake.figures.experiment_model:entries",
    # Beyond the thesis: the hull's RAOs by potential flow (cranedrake.hull, Capytaine).
    "hull": "cranedrake.figures.hull",
    # Beyond the thesis: landing on a lighter and lifting off (cranedrake.landing).
    "landing": "cranedrake.figures.landing",
    # Beyond the thesis: the controller in real time over LCM (cranedrake.realtime).
    "realtime": "cranedrake.figures.realtime",
}


#: Each entry's wall time [s] as measured in a whole reproduce on two cores (``summary.json``'s
#: ``wall_s``; the five longest 2026-12-25, the rest 2026-12-24), so that the pool starts the
#: longest first and ``estimate`` can say at the start how long the run will take.
COST = {
    "operability": 182,
    "scale_experiment": 106,
    "crane3d_checks": 76,
    "experiment_model": 55,
    "fig6_5": 34,
    "hull": 26,
    "landing": 106,  # with the swing law's transfers (2026-12-25, kernels compiled)
    "realtime": 21,
    "fig4_9": 26,
    "seas": 23,
    "crane3d_cases": 23,
    "fig6_3": 14,
    "fig6_7": 14,
    "fig5_2": 2,
    "fig5_3": 1,
}


def by_cost(names) -> list:
    """The entries the longest first (``COST``; 1 s for an entry not in it): the pool's
    order."""
    return sorted(names, key=lambda n: -COST.get(n, 1))


def estimate(names, jobs: int) -> float:
    """The run's wall time [s] by ``COST`` (1 s for an entry not in it), the longest first on
    ``jobs`` processes, as the pool runs them (``by_cost``)."""
    busy = [0.0] * max(1, min(jobs, len(names)))
    for name in by_cost(names):
        busy[busy.index(min(busy))] += COST.get(name, 1)
    return max(busy)


def _run_one(name: str, out: str) -> tuple[list[FigureResult], float]:
    """An entry is a module (its ``run``) or ``module:function``; it returns one FigureResult
    or a list of them (one per thesis figure). Returns them with the entry's wall time [s]."""
    start = time.perf_counter()
    module, _, function = FIGURES[name].partition(":")
    with warnings.catch_warnings():  # in a worker process too: the command's one line each
        warnings.showwarning = show_as_line
        result = getattr(import_module(module), function or "run")(out)
    return (result if isinstance(result, list) else [result]), time.perf_counter() - start


def select(only=None) -> list[str]:
    """The figures to run: all for ``None``, else those named (an empty list is an error)."""
    names = list(FIGURES) if only is None else list(only)
    if not names:
        raise ValueError(f"no figure named; choose from {', '.join(FIGURES)}")
    unknown = [n for n in names if n not in FIGURES]
    if unknown:
        raise ValueError(
            f"unknown figure(s) {', '.join(unknown)}; choose from {', '.join(FIGURES)}"
        )
    return names


def reproduce(out="results", only=None, jobs: int = 2, echo=print) -> dict[str, FigureResult]:
    """Run the figures (all, or those named in ``only``) into ``out``; write the summaries."""
    names = select(only)
    if jobs < 1:
        raise ValueError(f"jobs must be >= 1; got {jobs}")
    start = time.perf_counter()
    by_entry: dict[str, list[FigureResult]] = {}
    wall: dict[str, float] = {}

    def collect(name, done):
        by_entry[name], wall[name] = done
        echo(f"[{time.perf_counter() - start:6.1f} s] {name} done ({wall[name]:.1f} s)")

    # Everything is written into a staging folder and moved into ``out`` together at the end:
    # an interrupted or failed run leaves the previous results as they were.
    with staged(out) as stage:
        if jobs == 1 or len(names) == 1:
            for name in names:
                collect(name, _run_one(name, str(stage.path)))
        else:
            # Workers from a fork server, not forked from this process: a process that has
            # run the batch kernel (numba's GNU OpenMP threads) cannot be forked safely.
            with ProcessPoolExecutor(
                max_workers=min(jobs, len(names)),
                mp_context=multiprocessing.get_context("forkserver"),
            ) as pool:
                try:
                    futures = {
                        pool.submit(_run_one, name, str(stage.path)): name
                        for name in by_cost(names)
                    }
                    # Each entry reported as it finishes (the longest were started first).
                    for future in as_completed(futures):
                        collect(futures[future], future.result())
                except BaseException:
                    pool.shutdown(wait=False, cancel_futures=True)
                    raise
        # In the order of FIGURES, whatever order they finished in.
        results = merge([r for name in names for r in by_entry[name]])
        wall["total"] = time.perf_counter() - start
        write_summary(stage.path, results, wall)
        write_report(stage.path, results)
    return results


def merge(figure_results: list[FigureResult]) -> dict[str, FigureResult]:
    """By name; entries that report under one name (``crane3d_checks``, ``crane3d_cases``)
    are merged: rows and files in order, the longer horizon."""
    results: dict[str, FigureResult] = {}
    for r in figure_results:
        if r.name not in results:
            results[r.name] = r
            continue
        into = results[r.name]
        into.rows += r.rows
        into.files += r.files
        if r.horizon_s is not None:
            into.horizon_s = max(into.horizon_s or 0.0, r.horizon_s)
    return results


def write_summary(out: Path, results: dict[str, FigureResult], wall: dict | None = None) -> None:
    """``summary.json`` (every entry's values, and ``wall_s``: each entry's wall time [s] and
    the total) and ``summary.md``."""
    summary = {name: result.values() for name, result in results.items()}
    if wall is not None:
        summary["wall_s"] = {name: round(seconds, 2) for name, seconds in wall.items()}
    write_text(out / "summary.json", json.dumps(summary, indent=2, sort_keys=False) + "\n")
    lines = [
        "# cranedrake reproduce: computed against the thesis",
        "",
        "| figure | quantity | thesis | computed | unit | note |",
        "|---|---|---|---|---|---|",
    ]
    for name, result in results.items():
        for row in result.rows:
            thesis = "" if row.thesis is None else f"{row.thesis:g}"
            value = "none" if row.computed is None else f"{row.computed:.4g}"
            lines.append(f"| {name} | {row.key} | {thesis} | {value} | {row.unit} | {row.note} |")
        if result.horizon_s is not None:
            lines.append(f"| {name} | horizon_s | | {result.horizon_s:g} | s | simulated horizon |")
    lines += [
        "",
        "Files: " + ", ".join(f for r in results.values() for f in r.files if f.endswith(".png")),
        "",
    ]
    write_text(out / "summary.md", "\n".join(lines))


__all__ = ["FIGURES", "FigureResult", "Row", "reproduce", "select", "write_summary"]
