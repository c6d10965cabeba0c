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

import numpy as np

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


#: The North Atlantic's sea states 4 and 5 (Bales 1983, ``seas.sea_tables.north_atlantic``):
#: the mean Hs of each band [m] and its most probable Tp [s].
SEA_STATES = {"ss4": (1.88, 8.8), "ss5": (3.25, 9.7)}
#: The luff-rate limits [rad/s] at which the optimal bound is also given (the T-ACS drive's
#: 0.05 first).
BOUND_RATES = (0.05, 0.1, 0.2, 0.4)
#: The headings of the controllers' sea-state-4 figures [deg, MSS: 90 beam, 135 bow-quartering].
SS4_HEADINGS = {"beam": 90.0, "quartering": 135.0}


def _sea_state_cells(study):
    """The study on the sea-state-4 and -5 cells alone: Tp 8.8 and 9.7 s, Hs 1.88 and 3.25 m,
    beam and bow-quartering seas (its spectrum, spreading, MSS and controllers)."""
    g = study.grid
    heads = tuple(math.radians(h) for h in SS4_HEADINGS.values())
    grid = replace(
        g,
        hs=tuple(sorted(hs for hs, _ in SEA_STATES.values())),
        tp=tuple(sorted(tp for _, tp in SEA_STATES.values())),
        headings=heads,
        heading_probability=None,
    )
    t = study.sea_table  # its sea states at these periods (the cells judge no percentages)
    rows = [k for k, tp in enumerate(t.tp) if tp >= grid.tp[0] - 1e-9 and tp <= grid.tp[-1] + 1e-9]
    table = replace(
        t,
        labels=tuple(t.labels[k] for k in rows),
        hs_min=t.hs_min[rows],
        hs_max=t.hs_max[rows],
        tp=t.tp[rows],
        occurrence_pct=100.0 * t.occurrence_pct[rows] / np.sum(t.occurrence_pct[rows]),
        tp_range=None if t.tp_range is None else t.tp_range[rows],
    )
    return replace(study, grid=grid, sea_table=table, weather_windows=None)


def control(study, result) -> FigureResult:
    """The controllers' figures (``control.*``, docs/controllers.md): each controller's
    operability at 5 deg from the study (``pct_5deg``; ``best`` the highest of those with a
    law); the significant swing (the swing vector's, 2 sigma) of each controller in sea state
    4 from the beam and bow-quartering (3-D lanes, the study's MRU and seeds, 600 s from the
    stationary start); and the luff rate a drive needs for sea states 4 and 5 to be workable
    at 5 deg at both headings with the best of the designed family (``design.required_rates``,
    the linear model, the 3 h extreme); the largest commanded drive rate over its limit in
    every run. (The cable-angle observer's ``control.scale_*`` come from the experiment model's
    entry, ``experiment_model.scale_observer_rows``, where its records are already made.)"""
    from cranedrake.lanes.crane3d import STATISTICS as STATS3D
    from cranedrake.lanes.crane3d import run_batch3d
    from cranedrake.operability import optimal
    from cranedrake.operability.design import (
        candidate_responses,
        design_gains,
        feedback_table,
        required_rates,
        spectral_inputs,
    )
    from cranedrake.operability.lanes import OperabilityLanes

    fr = FigureResult("control", "controllers for real seas (docs/controllers.md)", None)
    ev, t5 = result.evaluation, result.threshold_index(5.0)
    pct = {c.name: float(ev.combined[t5, k]) for k, c in enumerate(study.controllers)}
    with_law = [c.name for c in study.controllers if c.kind != "none"]
    best = max(with_law, key=lambda n: pct[n])
    pct["best"] = pct[best]
    for name, value in pct.items():
        note = f"the best: {best}" if name == "best" else ""
        fr.rows.append(Row(f"pct_5deg_{name}", value, "%", note=note, path=("pct_5deg", name)))
    cells = _sea_state_cells(study)
    schedule = design_gains(cells) if any(c.kind == "designed" for c in cells.controllers) else None
    source = OperabilityLanes(cells, feedback_table(cells, schedule))
    lanes = source.lanes(0, len(source))
    batch = run_batch3d(lanes, cells.horizon, sample_period=cells.sample_period)
    stats = batch.stats.reshape(cells.shape + (-1,))
    swing = np.hypot(
        stats[..., STATS3D.index("significant_theta")],
        stats[..., STATS3D.index("significant_phi")],
    ).mean(axis=3)  # (C, J, I, K) over the seeds
    i4 = cells.grid.tp.index(SEA_STATES["ss4"][1])
    k4 = cells.grid.hs.index(SEA_STATES["ss4"][0])
    for j, heading in enumerate(SS4_HEADINGS):
        for c, ctrl in enumerate(cells.controllers):
            value = float(swing[c, j, i4, k4])
            fr.rows.append(
                Row(
                    f"ss4_sig_swing_deg_{heading}_{ctrl.name}",
                    math.degrees(value) if math.isfinite(value) else None,
                    "deg",
                    note=""
                    if math.isfinite(value)
                    else "a seed's law asked for a tip beyond the boom's reach (the run stopped)",
                    path=("ss4_sig_swing_deg", heading, ctrl.name),
                )
            )
    # the yardstick: the best any luff controller could do with this drive (and faster ones)
    inputs = spectral_inputs(study, 4000)  # the Wiener and the causal fronts' seas, once
    fronts = optimal.front(study, inputs=inputs)
    fr.rows.append(
        Row(
            "pct_5deg_optimal_bound",
            float(optimal.operability_bound(study, fronts)[t5]),
            "%",
            note="the Wiener bound (operability.optimal): no luff controller with this drive "
            "does better (in-plane, linear)",
            path=("pct_5deg", "optimal_bound"),
        )
    )
    fr.rows.append(
        Row(
            "pct_5deg_optimal",
            float(optimal.operability_bound(study, optimal.causal_front(study, inputs=inputs))[t5]),
            "%",
            note="the causal H2 (LQG) optimum with exact sensors (operability.optimal."
            "causal_front): the best a real controller could do with this drive (in-plane, "
            "linear)",
            path=("pct_5deg", "optimal"),
        )
    )
    limits = study.crane3d.limits
    for rate in BOUND_RATES:
        faster = replace(
            study, crane3d=replace(study.crane3d, limits=replace(limits, luff_rate=rate))
        )
        fr.rows.append(
            Row(
                f"optimal_bound_pct_5deg_luff_rate_{rate:g}",
                float(optimal.operability_bound(faster, fronts)[t5]),
                "%",
                path=("optimal_bound_pct_5deg_by_luff_rate", f"{rate:g}"),
            )
        )
    # the design's own answer where it ran (GainSchedule.required_rates), else the same
    # function on the candidates
    t5c = [round(math.degrees(t), 9) for t in cells.criteria.significant_swing].index(5.0)
    if schedule is not None:
        needs = schedule.required_rates[t5c, :, 0]  # (K, J, I)
    else:
        responses = candidate_responses(cells)
        needs = np.array(
            [required_rates(cells, hs, math.radians(5.0), responses)[0] for hs in cells.grid.hs]
        )
    for name, (hs, tp) in SEA_STATES.items():
        i, k = cells.grid.tp.index(tp), cells.grid.hs.index(hs)
        need = float(np.max(needs[k, :, i]))  # workable at both headings
        fr.rows.append(
            Row(
                f"required_luff_rate_rad_s_{name}",
                need if math.isfinite(need) else None,
                "rad/s",
                note=f"Hs {hs} m, Tp {tp} s, beam and bow-quartering; the drive's limit "
                f"{study.crane3d.limits.luff_rate:g} rad/s",
                path=("required_luff_rate_rad_s", name),
            )
        )
    # every run of the study and of sea state 4: the largest rate a drive was told to follow,
    # over its limit (the rate limiters keep it at most 1)
    column = STATS3D.index("peak_command_rate_over_limit")
    peaks = np.concatenate(
        [np.ravel(result.column("peak_command_rate_over_limit")), batch.stats[:, column]]
    )
    fr.rows.append(
        Row(
            "max_commanded_rate_over_limit",
            float(np.nanmax(peaks)),
            "",
            note=f"over {peaks.size} runs (the study's and sea state 4's), every drive with a "
            "rate limit",
        )
    )
    return fr


def run(out="results") -> list:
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
        if f.startswith("limiting_hs_curves_5") or f in ("gain_tradeoff.png", "required_rates.png")
    ]
    fr.files += [f"operability/{f}" for f in files if not f.endswith(".png")]
    return [fr, control(study, result)]


main = script_main(run, __doc__)
