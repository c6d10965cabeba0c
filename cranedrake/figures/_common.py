"""What every reproduced figure shares: its result record, file output and plotting setup."""

from __future__ import annotations

import argparse
from dataclasses import dataclass, field
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
# Titles and labels are literal text: a name like "x$^$" must not be parsed as mathtext.
matplotlib.rcParams["text.parse_math"] = False
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from cranedrake.files.outputs import (  # noqa: E402
    nest,
    output_folder,
    save_npz,
    save_png,
    staged,
)
from cranedrake.files.record import CSV_PERIOD  # noqa: E402


@dataclass
class Row:
    """One number of a figure: computed beside the thesis's (None when the thesis gives none)."""

    key: str
    computed: float | None  # None: the quantity did not occur (e.g. no strike in the run)
    unit: str
    thesis: float | None = None
    note: str = ""
    path: tuple | None = None  # in summary.json nested under these keys (``key`` is printed)


@dataclass
class FigureResult:
    name: str  # e.g. "fig6_5", the key in summary.json
    title: str
    horizon_s: float | None  # simulated horizon; None for a figure with no simulation
    rows: list[Row] = field(default_factory=list)
    files: list[str] = field(default_factory=list)

    def values(self) -> dict:
        """{key: value}; a row with a ``path`` nested under it ({"pct_5deg_3h": {"thesis":
        ...}})."""
        out = nest((row.path or (row.key,), row.computed) for row in self.rows)
        if self.horizon_s is not None:
            out["horizon_s"] = self.horizon_s
        return out

    def print(self) -> None:
        horizon = "" if self.horizon_s is None else f" (simulated horizon {self.horizon_s:g} s)"
        print(f"{self.name}: {self.title}{horizon}")
        for row in self.rows:
            thesis = "" if row.thesis is None else f"   thesis {row.thesis:g}"
            note = f"   ({row.note})" if row.note else ""
            value = "none" if row.computed is None else f"{row.computed:12.5g}"
            print(f"  {row.key:32s} {value:>12s} {row.unit:8s}{thesis}{note}")


def output_dir(out) -> Path:
    return output_folder(out)


def save_figure(
    fig, out: Path, stem: str, result: FigureResult, arrays: dict | None = None
) -> None:
    """``<stem>.png`` (and, with ``arrays``, the figure's data as ``<stem>.npz``)."""
    path = save_png(out / f"{stem}.png", fig)
    plt.close(fig)
    result.files.append(path.name)
    if arrays is not None:
        save_arrays(out, stem, result, arrays)


def plot_cable_and_boom(
    controlled, uncontrolled=None, title: str = "", controlled_label: str = "controlled"
):
    """The cable angle (the uncontrolled run dashed, if given), then, when the uncontrolled run
    is given, the controlled cable angle alone on its own scale (beside the uncontrolled swing
    it would be invisible), then the boom angle relative to the deck. Runs are anything with
    ``t``, ``theta`` and ``beta``; returns the figure."""
    rows = 3 if uncontrolled is not None else 2
    fig, axes = plt.subplots(rows, 1, figsize=(9, 2.6 * rows + 0.8), sharex=True)
    if uncontrolled is not None:
        axes[0].plot(uncontrolled.t, uncontrolled.theta, "--", lw=0.8, label="uncontrolled")
    axes[0].plot(controlled.t, controlled.theta, lw=1.0, label=controlled_label)
    axes[0].set_ylabel("theta [rad]")
    axes[0].legend(loc="upper left")
    axes[0].set_title("(a) cable angle")
    if uncontrolled is not None:
        axes[1].plot(controlled.t, controlled.theta, lw=0.8, color="C1")
        axes[1].set_ylabel("theta [rad]")
        axes[1].set_title(f"(a') cable angle, {controlled_label}, on its own scale")
    axes[-1].plot(controlled.t, controlled.beta, lw=0.8)
    axes[-1].set_ylabel("beta [rad]")
    axes[-1].set_title(
        f"({'c' if uncontrolled is not None else 'b'}) boom angle relative to "
        f"the deck, {controlled_label}"
    )
    axes[-1].set_xlabel("time [s]")
    for ax in axes:
        ax.grid(alpha=0.3)
    fig.suptitle(title)
    return fig


def save_arrays(out: Path, stem: str, result: FigureResult, arrays: dict) -> None:
    """A figure's data as ``<stem>.npz``, listed among its files: every sample, time bases in
    double precision and the signals in single (7 significant digits, far finer than any
    figure reads; the summaries' numbers are computed in double before). That keeps a whole
    reproduce under 100 MB."""
    small = {
        k: v.astype(np.float32)
        if isinstance(v, np.ndarray) and v.dtype == np.float64 and not k.split(".")[-1] == "t"
        else v
        for k, v in arrays.items()
    }
    result.files.append(save_npz(out / f"{stem}.npz", small).name)


def finish_time_panels(fig, axes, ylabel: str, title: str) -> None:
    """Stacked time-history panels: each labelled and gridded, time on the last, a title."""
    for ax in axes:
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("time [s]")
    fig.suptitle(title)


def save_runs(out: Path, stem: str, runs: dict, result: FigureResult, csv: bool = True) -> None:
    """Each ``RunRecord`` as ``<stem>_<run>.csv`` (if ``csv``) at ``CSV_PERIOD``, and all of
    them in ``<stem>.npz`` at full rate (keys ``<run>.<signal>``)."""
    arrays = {}
    for name, run in runs.items():
        arrays.update(run.arrays(f"{name}."))
        if csv:
            result.files.append(run.to_csv(out / f"{stem}_{name}.csv", CSV_PERIOD).name)
    save_arrays(out, stem, result, arrays)


def script_main(run, doc: str):
    """A command-line entry point for one figure: ``--out DIR``, then print its numbers."""

    def main(argv=None) -> None:
        parser = argparse.ArgumentParser(description=doc.strip().splitlines()[0])
        parser.add_argument("--out", default="results", help="output folder (default: results/)")
        with staged(parser.parse_args(argv).out) as stage:  # the figure's files together
            results = run(stage.path)
        for result in results if isinstance(results, list) else [results]:
            result.print()

    return main


__all__ = [
    "finish_time_panels",
    "save_arrays",
    "plot_cable_and_boom",
    "script_main",
    "FigureResult",
    "Row",
    "output_dir",
    "plt",
    "save_figure",
    "save_runs",
]
