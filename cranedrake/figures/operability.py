"""Beyond the thesis: in which seas the T-ACS crane can work, uncontrolled, with the thesis's
gains and with designed ones (``cranedrake.operability``).

The default study (``studies/tacs_operability.yaml``, package data: T-ACS crane 2 with its
89 ft hoist over the starboard side of the ``tacs1_proxy`` ship, beam and bow-quartering
seas, the North Atlantic's sea states) on a reduced grid, to stay within reproduce's budget:
Hs of 0.25 m, then in 0.5 m steps (the study: 0.25 m steps), Tp every 2 s (the study: 1 s),
2 seeds (the study: 3).
``cranedrake operability studies/tacs_operability.yaml`` runs the full one (about 2.5
minutes on two cores). The study's whole report goes to ``operability/``.
"""

from __future__ import annotations

import tempfile
from dataclasses import replace
from importlib import resources

from cranedrake.figures._common import FigureResult, Row, output_dir, script_main
from cranedrake.operability import hs_steps, run_operability
from cranedrake.operability.file import load_study
from cranedrake.operability.report import headline, write_outputs

#: The reduced grid of reproduce (module docstring).
HS_STEP, TP_STEP, SEEDS = 0.5, 2.0, 2


def default_study():
    """The default study, as its file gives it."""
    with resources.as_file(
        resources.files("cranedrake.data").joinpath("studies/tacs_operability.yaml")
    ) as path:
        return load_study(path)


def reduced(study):
    """The study on the reduced grid: its smallest Hs, then every ``HS_STEP``; its even
    periods (10 s among them); ``SEEDS`` seeds."""
    g = study.grid
    tp = tuple(t for t in g.tp if abs(t / TP_STEP - round(t / TP_STEP)) < 1e-9)
    hs = tuple(sorted({g.hs[0], *hs_steps(HS_STEP, g.hs[-1])}))
    return replace(study, grid=replace(g, hs=hs, tp=tp), seeds=min(SEEDS, study.seeds))


NOTES = {
    "pct_uncontrolled_5deg": "significant swing <= 5 deg and the other criteria, North "
    "Atlantic, mean over beam and bow-quartering seas",
    "pct_thesis_gains_5deg": "k = 0.05, tau = 2.5 s",
    "pct_designed_5deg": "the gain schedule (linear design, checked here in the time domain)",
    "limiting_hs_tp10_uncontrolled_m": "Tp 10 s, the least over the headings",
    "limiting_hs_tp10_designed_m": "Tp 10 s, the least over the headings",
    "linear_vs_nonlinear_rel_diff": "median at the smallest Hs, same realisations",
    "linear_vs_nonlinear_rel_diff_max": "largest at the smallest Hs",
    "study_wall_s": "design, runs and evaluation, reduced grid",
    "runs": "reduced grid",
}
UNITS = {"pct": "%", "limiting": "m", "study": "s"}


def run(out="results") -> FigureResult:
    out = output_dir(out)
    study = reduced(default_study())
    with tempfile.TemporaryDirectory(prefix="cranedrake-operability-") as chunks:
        result = run_operability(study, chunks)
    folder = out / "operability"
    folder.mkdir(exist_ok=True)
    files = write_outputs(result, folder)
    fr = FigureResult(
        "operability",
        "operability of the T-ACS crane in North-Atlantic seas "
        "(reduced grid; the full study: cranedrake operability)",
        study.horizon,
    )
    for key, value in headline(result).items():
        fr.rows.append(Row(key, value, UNITS.get(key.split("_")[0], ""), note=NOTES.get(key, "")))
    for r in result.recovery:
        slug = r.name.split(" ")[0].rstrip(",")
        fr.rows.append(
            Row(
                f"largest_return_{slug}{'_near_boundary' if 'boundary' in r.name else ''}_rad",
                r.largest_return,
                "rad",
                note=f"{r.name}: k = {r.gain:g}, tau = "
                f"{r.delay:g} s, decay {r.decay:.3g} 1/s; {r.failure}",
            )
        )
    fr.files += [
        f"operability/{f}"
        for f in files
        if f.startswith("limiting_hs_curves_5") or f == "gain_tradeoff.png"
    ]
    fr.files += [f"operability/{f}" for f in files if not f.endswith(".png")]
    return fr


main = script_main(run, __doc__)
