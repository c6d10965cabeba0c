"""Beyond the thesis: in which seas the T-ACS crane can work, uncontrolled, with the thesis's
gains and with designed ones (``cranedrake.operability``).

The default study (``studies/tacs_operability.yaml``, package data: T-ACS crane 2 with its
89 ft hoist in three dimensions, over the starboard side of the T-ACS hull, ``tacs1_bem``, in
short-crested seas from every heading of the port side, judged on the swing's 3 h extreme,
against the North Atlantic's sea states) on a reduced grid, to stay within reproduce's
budget: headings every 90 deg (the study: 30), Tp 6, 10 and 14 s (the study: every 1 s from
5 to 17), Hs of 0.25 m then in 0.5 m steps (the study: 0.25 m), 2 seeds (the study: 3).
``cranedrake operability studies/tacs_operability.yaml`` runs the full one. The study's
whole report goes to ``operability/``.
"""

from __future__ import annotations

import math
import tempfile
from dataclasses import replace
from importlib import resources

from cranedrake.figures._common import FigureResult, Row, output_dir, script_main
from cranedrake.operability import hs_steps, run_operability
from cranedrake.operability.file import load_study
from cranedrake.operability.report import headline, key_name, write_outputs

#: The reduced grid of reproduce (module docstring).
HS_STEP, TPS, HEADING_STEP_DEG, SEEDS = 0.5, (6.0, 10.0, 14.0), 90.0, 2


def study_file(name: str = "tacs_operability"):
    """A shipped study (package data ``studies/<name>.yaml``), as its file gives it."""
    with resources.as_file(
        resources.files("cranedrake.data").joinpath(f"studies/{name}.yaml")
    ) as path:
        return load_study(path)


def default_study():
    """The default study, as its file gives it."""
    return study_file()


def reduced(study, tps=TPS, heading_step_deg=HEADING_STEP_DEG):
    """The study on the reduced grid: its smallest Hs, then every ``HS_STEP``; the periods
    ``tps`` that it has; its headings on multiples of ``heading_step_deg``; ``SEEDS`` seeds."""
    g = study.grid
    tp = tuple(t for t in g.tp if any(abs(t - x) < 1e-9 for x in tps))
    keep = [
        j
        for j, h in enumerate(g.headings)
        if abs(math.degrees(h) / heading_step_deg - round(math.degrees(h) / heading_step_deg))
        < 1e-9
    ]
    heads = tuple(g.headings[j] for j in keep) or g.headings
    prob = g.heading_probability
    if prob is not None and keep:
        total = sum(prob[j] for j in keep)
        prob = tuple(prob[j] / total for j in keep)
    hs = tuple(sorted({g.hs[0], *hs_steps(HS_STEP, g.hs[-1])}))
    return replace(
        study,
        grid=replace(g, hs=hs, tp=tp or g.tp, headings=heads, heading_probability=prob),
        seeds=min(SEEDS, study.seeds),
    )


NOTES = {
    "pct_uncontrolled_5deg": "the swing's 3 h extreme (p = 0.9) <= 5 deg and the other "
    "criteria, North Atlantic, short-crested, every heading of the reduced grid",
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
        name = key_name(key)
        unit = UNITS.get(name.split("_")[0], "")
        path = key if isinstance(key, tuple) else None
        fr.rows.append(Row(name, value, unit, note=NOTES.get(name, ""), path=path))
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
