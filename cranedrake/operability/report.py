"""The operability study's outputs: an HTML report with its figures, every number as CSV, and
``summary.json`` with the headline keys (``headline``).

Figures: the limiting Hs over Tp x heading per controller (heat maps, one per significant-swing
limit); the limiting-Hs curves over Tp, one per controller, with the linear (stationary)
estimate dashed, the sea-state table's Hs bands and the DNV-RP-H103 steepness bound
(T_z >= 8.9 sqrt(Hs / g), T_p = 1.408 T_z for a PM sea: no sea above it); the gain design's
trade-off (the linear limiting Hs against k, at the best delay for each k); and the
nonlinear-over-linear significant swing against Hs, where the two part.
"""

from __future__ import annotations

import csv
import html
import io
import json
import math
from pathlib import Path

import numpy as np

from cranedrake.figures._common import plt
from cranedrake.files.outputs import nest, save_png, write_text
from cranedrake.operability import CRITERIA, TIP_STATISTICS, OperabilityResult, linear_limiting_hs
from cranedrake.operability.evaluation import limit_text
from cranedrake.operability.figures import (
    _curves,
    _deg,
    _governing_series,
    _heatmaps,
    _linear_vs_nonlinear,
    _polar,
    _required_rates,
    _sea_check,
    _sea_state_rates,
    _tradeoff,
)
from cranedrake.seas.sea_tables import pm_tp_over_tz


def headline(result: OperabilityResult) -> dict:
    """The summary keys (``operability.*``): percent operability at the 5 deg swing limit (over
    the study's headings, weighted by their probabilities) for the uncontrolled crane, the
    thesis's gains (the controller named ``thesis``) and the designed schedule; with the
    swing's extreme as the statistic, ``pct_5deg_<exposure>h.<controller>`` (every
    controller, all headings; ``pct_5deg_3h`` for the default 3 h) and
    ``pct_5deg_<exposure>h_by_heading.<heading>.<controller>``; the limiting Hs at Tp =
    10 s (the least over the headings); with a bins table that has Tp ranges, how far
    (percentage points, the largest over the controllers) spreading each bin over its Tp range
    moves the 5 deg figure, and how much of the spread occurrence lies beyond the grid's
    periods; the uncontrolled crane's time-domain significant swing over the stationary
    spectral value (median over its cells, ``OperabilityResult.stationary_ratio``); the median
    relative difference of the linear and nonlinear significant swings at the smallest Hs; the
    study's wall time and number of runs. A nested key is a tuple (``nested`` makes the
    JSON object; ``key_name`` its printed name)."""
    st, ev = result.study, result.evaluation
    t5 = result.threshold_index(5.0)
    i10 = [i for i, tp in enumerate(st.grid.tp) if abs(tp - 10.0) < 1e-9]
    out = {}
    for key, c in (
        ("uncontrolled", result.controller_index("none")),
        ("thesis_gains", result.controller_index("delayed_feedback", "thesis")),
        ("designed", result.controller_index("designed")),
    ):
        if t5 is not None and c is not None:
            out[f"pct_{key}_5deg"] = float(ev.combined[t5, c])
            if i10 and key != "thesis_gains":
                out[f"limiting_hs_tp10_{key}_m"] = float(np.min(ev.limiting_hs[t5, c, :, i10[0]]))
    cr = st.criteria
    if t5 is not None and cr.swing_statistic == "extreme":
        name = f"pct_5deg_{cr.exposure / 3600:g}h"  # pct_5deg_3h for the default 3 h
        for c, ctrl in enumerate(st.controllers):
            out[(name, ctrl.name)] = float(ev.combined[t5, c])
            for j, head in enumerate(st.grid.headings):
                key = (f"{name}_by_heading", f"{_deg(head):g}", ctrl.name)
                out[key] = float(ev.percent[t5, c, j])
    if ev.percent_spread is not None and t5 is not None:
        # percentage points, the largest over the controllers
        out["scatter_vs_bins_pct_diff"] = float(
            np.max(np.abs((ev.percent_spread[t5] - ev.percent[t5]) @ st.grid.heading_weights))
        )
        out["spread_outside_grid_pct"] = ev.spread_outside_pct
    if st.start == "stationary":
        early = early_strikes(result)
        out["stationary_start_early_strikes"] = int(early.sum())
        out["early_strikes_below_limit"] = int(_below_limit(result, early).sum())
    diff, within = design_vs_check(result)
    if diff.size:
        out["design_vs_check_limit_rel_diff"] = float(np.median(diff))
        out["design_within_check_step_pct"] = 100.0 * float(np.mean(within))
    c0 = result.controller_index("none")
    if c0 is not None:
        out["stationary_ratio_uncontrolled"] = float(np.median(result.stationary_ratio(c0)))
    if result.windows is not None and t5 is not None:
        for c, ctrl in enumerate(st.controllers):
            w = result.windows[t5, c]
            out[("windows_5deg", ctrl.name, "p_start")] = w.p_start
            out[("windows_5deg", ctrl.name, "p_within_24h")] = w.p_within.get(24.0, math.nan)
            out[("windows_5deg", ctrl.name, "mean_wait_h")] = w.mean_wait_h
    rel = result.linear_vs_nonlinear()
    out["linear_vs_nonlinear_rel_diff"] = float(np.median(rel))
    out["linear_vs_nonlinear_rel_diff_max"] = float(np.max(rel))
    out["study_wall_s"] = float(result.wall_s)
    out["runs"] = int(np.prod(st.shape))
    return out


def _sea_states(study):
    """The sea states that name a result: the study's own table if it is of sea-state bins,
    else the North Atlantic's (Bales 1983: the WMO codes' Hs bands with their most probable
    Tp)."""
    from cranedrake.seas import sea_tables

    table = study.sea_table
    return table if table.kind == "bins" else sea_tables.north_atlantic()


def answer(result: OperabilityResult) -> dict:
    """The study's own answer, from its own criteria, controllers and headings (the terminal
    summary and ``summary.json``'s ``answer``): for each significant-swing limit, each
    controller's percent of the sea-state table's time workable (its headings weighted, and per
    heading); per heading the highest sea state workable (``_sea_states``: its whole Hs band
    below the limit at its period, ``limit_at``), or None below the lowest; and the limiting
    Hs per heading and Tp as text (``limit_text``). Keys: ``<limit>deg``, the controllers'
    names, the headings in degrees, the periods in seconds."""
    from cranedrake.operability.evaluation import limit_at

    st, ev, g = result.study, result.evaluation, result.study.grid
    states = _sea_states(st)
    out: dict = {"sea_state_table": st.sea_table.name, "sea_states_named_by": states.name}
    for t, limit in enumerate(st.criteria.significant_swing):
        lim_key = f"{_deg(limit):g}deg"
        for c, ctrl in enumerate(st.controllers):
            out[("pct_operable", lim_key, ctrl.name)] = float(ev.combined[t, c])
            for j, head in enumerate(g.headings):
                h = f"{_deg(head):g}"
                out[("pct_operable_by_heading", lim_key, h, ctrl.name)] = float(ev.percent[t, c, j])
                frac = states.workable_fraction(limit_at(g.tp, ev.limiting_hs[t, c, j], states.tp))
                whole = [states.labels[r] for r in range(len(states.labels)) if frac[r] >= 1.0]
                out[("highest_sea_state", lim_key, h, ctrl.name)] = whole[-1] if whole else None
                for i, tp in enumerate(g.tp):
                    out[("limiting_hs_m", lim_key, ctrl.name, h, f"{tp:g}")] = limit_text(
                        float(ev.limiting_hs[t, c, j, i]), bool(ev.at_top[t, c, j, i]), g.hs
                    )
    return out


def answer_lines(result: OperabilityResult) -> list[str]:
    """``answer`` as the lines the command prints: per limit, each controller's percent of the
    time and its highest workable sea state per heading ("-": not even the lowest)."""
    st, g = result.study, result.study.grid
    a = answer(result)
    heads = [f"{_deg(h):g}" for h in g.headings]
    names = [c.name for c in st.controllers]
    width = max(len("controller"), *(len(n) for n in names))
    lines = [
        f"the percent of the {st.sea_table.name} table's time workable, and per heading [deg] "
        f"the highest sea state workable ({a['sea_states_named_by']} codes):"
    ]
    for limit in st.criteria.significant_swing:
        key = f"{_deg(limit):g}deg"
        lines.append(f"  significant swing <= {_deg(limit):g} deg")
        lines.append(f"    {'controller':{width}}  time %  " + " ".join(f"{h:>4}" for h in heads))
        for n in names:
            states = [a[("highest_sea_state", key, h, n)] for h in heads]
            lines.append(
                f"    {n:{width}}  {a[('pct_operable', key, n)]:6.1f}  "
                + " ".join(f"{'-' if x is None else x:>4}" for x in states)
            )
    if result.transfer is not None:
        tr = result.transfer
        lines.append("  the transfer to the lighter (landing and lift-off), time %: " + ", ".join(
            f"{m} {v:.1f}" for m, v in tr["pct_transfer"].items()))  # fmt: skip
    return lines


def early_strikes(result: OperabilityResult) -> np.ndarray:
    """(C, J, I, S, K) bool: the lanes that struck the boom within one pendulum period of a
    stationary start. The start is the linear response's; where that is far beyond the small
    swings it holds for (a sharp resonance, a large Hs), the cargo starts where it strikes at
    once. Such a cell fails on the strike, as it would on its swing; ``_below_limit`` counts
    those that would change a limiting Hs (none, when every one lies above its column's
    first failure)."""
    t = result.column("strike_time")
    return np.isfinite(t) & (t < result.study.crane.cargo.period)


def _below_limit(result: OperabilityResult, lanes: np.ndarray) -> np.ndarray:
    """Of ``lanes`` (C, J, I, S, K), those at an Hs at or below the first failure of their
    (controller, heading, Tp) column at the largest swing limit, where they decide it."""
    ev = result.evaluation
    hs = np.asarray(result.study.grid.hs)
    first_fail = ev.limiting_hs[-1] + 1e-9  # the last Hs that passed; the next one failed
    k_next = np.searchsorted(hs, first_fail, side="left")  # index of the first failure
    k = np.arange(hs.size)
    decides = k[None, None, None, :] <= k_next[..., None]  # (C, J, I, K)
    return lanes & decides[:, :, :, None, :]


def design_vs_check(result: OperabilityResult) -> tuple:
    """(|designed - checked| / checked, the designed limit within the check's step) of the
    designed controller's limiting Hs, the design's linear one
    (``GainSchedule.limiting_hs_by_threshold``) against the time-domain runs', at every swing
    limit and (heading, Tp) where the runs found a limit inside the grid (above 0 and below
    its top). The runs' limit is a grid Hs, the last that passed: the design agrees with it
    when its limit lies between that Hs and the next one up (``within``), the relative
    difference then only the grid's quantisation. Empty without a designed controller."""
    sch, c = result.schedule, result.controller_index("designed")
    if sch is None or c is None:
        return np.zeros(0), np.zeros(0, dtype=bool)
    ev, hs = result.evaluation, np.asarray(result.study.grid.hs)
    diff, within = [], []
    for t, limit in enumerate(result.study.criteria.significant_swing):
        if limit not in sch.thresholds:
            continue
        design = sch.limiting_hs_by_threshold[sch.thresholds.index(limit)]
        check = ev.limiting_hs[t, c]
        inside = (check > 0) & ~ev.at_top[t, c]
        above = hs[np.minimum(np.searchsorted(hs, check[inside], side="right"), hs.size - 1)]
        d = design[inside]
        diff.append(np.abs(d - check[inside]) / check[inside])
        within.append((d >= check[inside] - 1e-9) & (d < above + 1e-9))
    if not diff:
        return np.zeros(0), np.zeros(0, dtype=bool)
    return np.concatenate(diff), np.concatenate(within)


def key_name(key) -> str:
    """A headline key as printed: a nested one's parts joined by dots."""
    return ".".join(key) if isinstance(key, tuple) else key


def nested(values: dict) -> dict:
    """The headline as a JSON object, its tuple keys nested (``files.outputs.nest``)."""
    return nest((k if isinstance(k, tuple) else (k,), v) for k, v in values.items())


def _csv(rows: list, header: list) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    w.writerows(rows)
    return buf.getvalue()


def _tables(result: OperabilityResult) -> dict:
    st, ev, g = result.study, result.evaluation, result.study.grid
    names = [c.name for c in st.controllers]
    limits = [f"{_deg(t):g}" for t in st.criteria.significant_swing]
    heads = [f"{_deg(h):g}" for h in g.headings]
    spectral = result.companion.spectral
    cells = []
    for c, j, i, k in np.ndindex(*ev.sig_mean.shape):
        row = [
            names[c],
            heads[j],
            g.tp[i],
            g.hs[k],
            f"{_deg(ev.sig_mean[c, j, i, k]):.4g}",
            f"{_deg(ev.sig_spread[c, j, i, k]):.4g}",
            f"{_deg(ev.extreme[c, j, i, k]):.4g}",
            f"{_deg(ev.extreme_se[c, j, i, k]):.4g}",
            f"{_deg(ev.peak_mean[c, j, i, k]):.4g}",
            f"{_deg(ev.peak_max[c, j, i, k]):.4g}",
            f"{ev.rate_max[c, j, i, k]:.4g}",
            f"{ev.torque_max[c, j, i, k]:.5g}",
            int(ev.strikes[c, j, i, k]),
            int(ev.unreachable[c, j, i, k]),
            f"{_deg(spectral[c, j, i] * g.hs[k]):.4g}",
        ] + [
            f"{v:.4g}"
            for f in TIP_STATISTICS
            for v in (getattr(ev, f)[c, j, i, k], ev.tip_extreme[f][c, j, i, k])
        ]
        for t in range(len(limits)):
            row += [ev.governing[t, c, j, i, k], bool(ev.workable[t, c, j, i, k])]
        cells.append(row)
    cell_header = [
        "controller",
        "heading_deg",
        "tp_s",
        "hs_m",
        "significant_swing_deg",
        "significant_swing_spread_deg",
        "extreme_deg",
        "extreme_se_deg",
        "peak_mean_deg",
        "peak_max_deg",
        "luff_rate_max_rad_s",
        "luff_torque_max_Nm",
        "strikes",
        "unreachable",
        "linear_significant_swing_deg",
        "tip_heave_significant_m",
        "tip_heave_extreme_m",
        "tip_velocity_significant_m_s",
        "tip_velocity_extreme_m_s",
        "cargo_excursion_significant_m",
        "cargo_excursion_extreme_m",
    ] + [f"{kind}_{lim}deg" for lim in limits for kind in ("governing", "workable")]
    lim_rows, pct_rows = [], []
    for t, c, j in np.ndindex(*ev.percent.shape):
        pct_rows.append([names[c], limits[t], heads[j], f"{ev.percent[t, c, j]:.2f}"])
        lin = linear_limiting_hs(st, spectral[c, j], 0.0, st.criteria.significant_swing[t])
        for i in range(len(g.tp)):
            lim_rows.append(
                [
                    names[c],
                    limits[t],
                    heads[j],
                    g.tp[i],
                    f"{ev.limiting_hs[t, c, j, i]:g}",
                    bool(ev.at_top[t, c, j, i]),
                    limit_text(ev.limiting_hs[t, c, j, i], ev.at_top[t, c, j, i], g.hs),
                    f"{lin[i]:.4g}",
                ]
            )
    out = {
        "cells.csv": _csv(cells, cell_header),
        "limiting_hs.csv": _csv(
            lim_rows,
            [
                "controller",
                "significant_swing_limit_deg",
                "heading_deg",
                "tp_s",
                "limiting_hs_m",
                "at_grid_top",
                "limiting_hs",
                "linear_limiting_hs_m",
            ],
        ),
        "operability.csv": _csv(
            pct_rows,
            ["controller", "significant_swing_limit_deg", "heading_deg", "percent_operable"],
        ),
    }
    sch = result.schedule
    if sch is not None:
        rows = [
            [
                heads[j],
                g.tp[i],
                f"{sch.gain[j, i]:g}",
                f"{sch.delay[j, i]:g}",
                f"{sch.damping_ratio[j, i]:.4g}",
                f"{_deg(sch.swing_per_m[j, i]):.4g}",
                f"{sch.rate_per_m[j, i]:.4g}",
            ]
            + [f"{v:.4g}" for v in sch.limiting_hs_by_threshold[:, j, i]]
            + [f"{sch.score[j, i]:.4g}"]
            + [f"{1.0 if sch.cancellation is None else sch.cancellation[j, i]:g}"]
            for j, i in np.ndindex(*sch.gain.shape)
        ]
        out["gain_schedule.csv"] = _csv(
            rows,
            [
                "heading_deg",
                "tp_s",
                "gain_k",
                "delay_s",
                "damping_ratio",
                "linear_significant_swing_deg_per_m",
                "linear_significant_luff_rate_per_m",
            ]
            + [f"linear_limiting_hs_m_at_{_deg(t):g}deg" for t in sch.thresholds]
            + ["score", "cancellation_w"],
        )
        if sch.required_rates is not None:  # the crane maker's question (design.required_rates)
            out["required_rates.csv"] = _csv(
                [
                    [
                        f"{_deg(t):g}",
                        heads[j],
                        g.tp[i],
                        f"{hs:g}",
                        f"{sch.required_rates[a, k, 0, j, i]:.4g}",
                        f"{sch.required_rates[a, k, 1, j, i]:.4g}",
                    ]
                    for a, t in enumerate(sch.thresholds)
                    for k, hs in enumerate(g.hs)
                    for j, i in np.ndindex(*sch.gain.shape)
                ],
                [
                    "swing_limit_deg",
                    "heading_deg",
                    "tp_s",
                    "hs_m",
                    "required_luff_rate_rad_s",
                    "required_slew_rate_rad_s",
                ],
            )
        by_state = sch.required_rates_by_sea_state
        if by_state is not None:  # the same per row of the sea-state table
            table = st.sea_table
            out["required_rates_by_sea_state.csv"] = _csv(
                [
                    [
                        f"{_deg(t):g}",
                        table.labels[r],
                        f"{table.hs_min[r]:g}",
                        f"{table.hs_max[r]:g}",
                        f"{table.tp[r]:g}",
                        "" if table.occurrence_pct is None else f"{table.occurrence_pct[r]:g}",
                        heading,
                        f"{luff:.4g}",
                        f"{slew:.4g}",
                    ]
                    for a, t in enumerate(sch.thresholds)
                    for r in range(len(table.labels))
                    for heading, luff, slew in [
                        ("every", *_worst(by_state[a, r])),
                        *(
                            (heads[j], by_state[a, r, 0, j], by_state[a, r, 1, j])
                            for j in range(len(heads))
                        ),
                    ]
                ],
                [
                    "swing_limit_deg",
                    "sea_state",
                    "hs_min_m",
                    "hs_max_m",
                    "tp_s",
                    "occurrence_pct",
                    "heading_deg",
                    "required_luff_rate_rad_s",
                    "required_slew_rate_rad_s",
                ],
            )
    if result.windows is not None:
        waits = list(next(iter(result.windows.flat)).p_within)
        rows = []
        for t, c in np.ndindex(*result.windows.shape):
            w = result.windows[t, c]
            rows.append(
                [
                    names[c],
                    limits[t],
                    f"{w.reference_h:g}",
                    f"{w.workable_pct:.3f}",
                    f"{w.p_start:.4f}",
                ]
                + [f"{w.p_within[h]:.4f}" for h in waits]
                + [f"{w.mean_wait_h:.4g}", w.censored, w.windows]
                + [f"{v:.4f}" for v in w.p_start_by_month]
            )
        out["weather_windows.csv"] = _csv(
            rows,
            [
                "controller",
                "significant_swing_limit_deg",
                "reference_period_h",
                "workable_pct",
                "p_start",
            ]
            + [f"p_within_{h:g}h" for h in waits]
            + ["mean_wait_h", "censored_starts", "windows"]
            + [f"p_start_month_{m + 1:02d}" for m in range(12)],
        )
    out["recovery.csv"] = _csv(
        [
            [r.name, r.gain, r.delay, f"{r.decay:.5g}", r.largest_return, r.failure]
            for r in result.recovery
        ],
        ["loop", "gain_k", "delay_s", "decay_per_s", "largest_return_rad", "next_release"],
    )
    return out


def _reached_states(result: OperabilityResult, t: int) -> list:
    """Per controller, the highest sea state of the scale table (thesis Table 1.1) whose band
    lies wholly below the limiting Hs at its period at every heading."""
    st, ev, g = result.study, result.evaluation, result.study.grid
    table = st.scale_table
    out = []
    for c, ctrl in enumerate(st.controllers):
        best = "none"
        for label, hi, tp in zip(table.labels, table.hs_max, table.tp):
            inside = g.tp[0] <= tp <= g.tp[-1]
            lims = [np.interp(tp, g.tp, ev.limiting_hs[t, c, j]) for j in range(len(g.headings))]
            if inside and min(lims) >= hi:
                best = label
            elif inside:
                break
        out.append((ctrl.name, best))
    return out


def _worst(rates) -> tuple:
    """(luff, slew) over every heading of a (2, J) block: the largest need, NaN if any heading
    has no candidate that meets the limit."""
    return tuple(float(np.nan) if np.any(np.isnan(row)) else float(np.max(row)) for row in rates)


def write_outputs(result: OperabilityResult, out) -> list:
    """Every output of the study into the folder ``out`` (staged by the caller); returns the
    file names."""
    out = Path(out)
    st = result.study
    files = []
    for name, text in _tables(result).items():
        files.append(write_text(out / name, text).name)
    figures = {}
    for t, lim in enumerate(st.criteria.significant_swing):
        figures[f"limiting_hs_map_{_deg(lim):g}deg.png"] = _heatmaps(result, t)
        figures[f"limiting_hs_curves_{_deg(lim):g}deg.png"] = _curves(result, t)
        figures[f"limiting_hs_polar_{_deg(lim):g}deg.png"] = _polar(result, t)
    if result.schedule is not None:
        figures["gain_tradeoff.png"] = _tradeoff(result)
        if result.schedule.required_rates is not None:
            figures["required_rates.png"] = _required_rates(result)
        if result.schedule.required_rates_by_sea_state is not None:
            figures["required_rates_by_sea_state.png"] = _sea_state_rates(result)
    figures["linear_vs_nonlinear.png"] = _linear_vs_nonlinear(result)
    figures["sea_check.png"] = _sea_check(result)
    figures["governing_cells.png"] = _governing_series(result)
    # The ship's RAOs at its centre of gravity, at the study's headings (hull.plots).
    from cranedrake.hull.plots import rao_figure

    figures["ship_rao.png"] = rao_figure(st.rao, headings_deg=[_deg(h) for h in st.grid.headings])
    for name, fig in figures.items():
        files.append(save_png(out / name, fig).name)
        plt.close(fig)
    summary = headline(result)
    files.append(
        write_text(
            out / "summary.json",
            json.dumps(
                {
                    "operability": nested(summary),
                    "answer": nested(answer(result)),
                    **({"transfer": result.transfer} if result.transfer is not None else {}),
                },
                indent=1,
                sort_keys=True,
            )
            + "\n",
        ).name
    )
    files.append(_html(result, out, figures, summary).name)
    return files


def _transfer_html(tr: dict, heads: list) -> str:
    """The transfer's section (``landing.study.transfer_operability``)."""
    c = tr["criteria"]
    swing = "" if c["swing_limit_deg"] is None else f", swing within {c['swing_limit_deg']:g} deg"
    modes = list(tr["pct_transfer"])
    rows = "".join(
        f"<tr><td>{html.escape(m)}</td>"
        + "".join(
            f"<td>{tr['by_heading'][h][m]['pct_transfer']:.1f} % "
            f"(Hs {tr['by_heading'][h][m]['limiting_hs_m']:.2f} m)</td>"
            for h in tr["by_heading"]
        )
        + f"<td>{tr['pct_transfer'][m]:.1f} %</td></tr>"
        for m in modes
    )
    return (
        "<h2>The transfer to the lighter</h2><p>Landings and lift-offs on the lighter "
        f"(cranedrake.landing), {tr['seeds']} per Hs, heading and mode, at Hs "
        + ", ".join(f"{h:g}" for h in tr["hs_m"])
        + " m (each at the table's period): a transfer is safe if it touches down within "
        f"{c['impact_limit_m_s']:g} m/s, its rope's peak tension stays within "
        f"{c['snap_limit']:.2f} x the weight, it lifts off without a re-hit and is clear "
        f"within {c['window_s']:g} s{swing}. The percent of the table's time with at least "
        f"{c['required']:.0%} of transfers safe (the limiting Hs):</p><table><tr><th>mode</th>"
        + "".join(f"<th>{h} deg</th>" for h in tr["by_heading"])
        + "<th>all headings</th></tr>"
        + rows
        + "</table>"
    )


def _html(result: OperabilityResult, out: Path, figures: dict, summary: dict) -> Path:
    st, ev, g = result.study, result.evaluation, result.study.grid
    esc = html.escape
    names = [c.name for c in st.controllers]
    heads = [f"{_deg(h):g}" for h in g.headings]
    parts = [
        '<!DOCTYPE html><html lang="en"><head><meta charset="utf-8">',
        f"<title>operability: {esc(st.name)}</title><style>",
        "body{font-family:sans-serif;max-width:1200px;margin:2em auto;padding:0 1em}",
        "table{border-collapse:collapse;margin:0.5em 0}td,th{border:1px solid #bbb;",
        "padding:2px 8px;text-align:right}img{max-width:100%}</style></head><body>",
        f"<h1>Operability: {esc(st.name)}</h1>",
        f"<p>Crane ({'in three dimensions' if st.crane3d is not None else 'planar'}): "
        f"cable {st.crane.cargo.cable_length:.4g} m (pendulum period "
        f"{st.crane.cargo.period:.3g} s), damping {st.crane.cargo.damping:g} 1/s, boom "
        f"slewed {_deg(st.slew):g} deg from the bow; ship RAOs {esc(st.rao.name)}; "
        f"{np.prod(st.shape)} runs of {st.horizon:g} s (statistics over the last "
        f"{st.duration:g} s), {st.seeds} seeds per cell, {g.spectrum} (gamma "
        f"{g.gamma:g}); sea states: {esc(st.sea_table.source or st.sea_table.name)}. "
        f"Study wall time {result.wall_s:.0f} s. The numbers: "
        + ", ".join(
            f'<a href="{n}">{n}</a>'
            for n in (
                "cells.csv",
                "limiting_hs.csv",
                "operability.csv",
                "gain_schedule.csv",
                "required_rates.csv",
                "required_rates_by_sea_state.csv",
                "recovery.csv",
                "summary.json",
            )
            + (("weather_windows.csv",) if result.windows is not None else ())
        )
        + ".</p>",
    ]
    parts.append(
        "<h2>Percent operability</h2><p>Over the sea-state table, per heading and over "
        "every heading weighted by its probability ("
        + ", ".join(f"{h} deg {w:.3g}" for h, w in zip(heads, g.heading_weights, strict=True))
        + "). The limits bound the "
        + (
            f"swing's extreme over {st.criteria.exposure / 3600:g} h, not exceeded with "
            f"probability {st.criteria.non_exceedance:g}"
            if st.criteria.swing_statistic == "extreme"
            else "significant swing (2 sigma)"
        )
        + ".</p><table><tr><th>controller</th><th>limit</th>"
        + "".join(f"<th>{h} deg</th>" for h in heads)
        + "<th>all headings</th></tr>"
    )
    for t, lim in enumerate(st.criteria.significant_swing):
        for c, name in enumerate(names):
            parts.append(
                f"<tr><td>{esc(name)}</td><td>{_deg(lim):g} deg</td>"
                + "".join(f"<td>{v:.1f} %</td>" for v in ev.percent[t, c])
                + f"<td>{ev.combined[t, c]:.1f} %</td></tr>"
            )
    parts.append("</table>")
    t_last = len(st.criteria.significant_swing) - 1
    parts.append(
        f"<p>Highest sea state of the thesis's Table 1.1 (periods read as T_z, "
        f"T_p = {pm_tp_over_tz():.3f} T_z) workable at every heading, at "
        f"{_deg(st.criteria.significant_swing[t_last]):g} deg: "
        + "; ".join(f"{esc(n)}: {esc(s)}" for n, s in _reached_states(result, t_last))
        + ".</p>"
    )
    if result.transfer is not None:
        parts.append(_transfer_html(result.transfer, heads))
    for name in figures:
        parts.append(f'<img src="{esc(name)}" alt="{esc(name)}">')
    gov = {}
    for crit in list(CRITERIA) + ["strike", "reach"]:
        gov[crit] = int(np.sum(ev.governing[t_last][~ev.workable[t_last]] == crit))
    parts.append(
        "<h2>What governs</h2><p>Failed cells by governing criterion at "
        f"{_deg(st.criteria.significant_swing[t_last]):g} deg: "
        + ", ".join(f"{k} {v}" for k, v in gov.items() if v)
        + ". A torque criterion counts the dynamic torque beyond the boom's static moment "
        "(its utilisation is that over the drive's torque beyond the static moment), and the "
        "luff rate (planar) its extreme over the exposure, the design's statistic.</p>"
    )
    if ev.percent_spread is not None:
        rows = ", ".join(
            f"{c.name} {ev.combined[t_last, i]:.1f} % against "
            f"{ev.percent_spread[t_last, i] @ g.heading_weights:.1f} %"
            for i, c in enumerate(st.controllers)
        )
        parts.append(
            "<h2>Sea-state bins and their periods</h2><p>At "
            f"{_deg(st.criteria.significant_swing[t_last]):g} deg, one period per sea state "
            f"against each state spread over its period range (sea_tables.spread): {rows}. "
            f"{ev.spread_outside_pct:.1f} % of the spread occurrence lies at periods beyond "
            "the grid's, counted with the limit at the nearest grid period.</p>"
        )
    if "stationary_start_early_strikes" in summary:
        parts.append(
            "<h2>The stationary start</h2><p>Every run starts on the linear stationary "
            f"response to its sea. {summary['stationary_start_early_strikes']} lanes struck "
            "the boom within one pendulum period of it "
            f"({summary['early_strikes_below_limit']} at or below "
            "their column's first failure, where they decide a limiting Hs): there the "
            "linear start lies beyond the small swings it holds for, and the cell fails on "
            "the strike as it would on its swing.</p>"
        )
    if result.windows is not None:
        parts.append(_windows_html(result, t_last))
    rel = result.linear_vs_nonlinear()
    parts.append(
        "<h2>Linear and nonlinear</h2><p>On the same realisations over the same "
        f"window, at the smallest Hs ({g.hs[0]:g} m): |nonlinear - linear| / linear "
        f"of the significant swing is {np.median(rel):.3f} (median), "
        f"{np.percentile(rel, 90):.3f} (90th percentile), {np.max(rel):.3f} (largest) "
        "over every controller, heading, Tp and seed. The figure shows the ratio "
        "as Hs grows: where it leaves the band, nonlinearity (the boom's finite "
        "tracking, the cargo's large angles) parts the two.</p>"
    )
    sch = result.schedule
    if sch is not None:
        parts.append(
            "<h2>Gain schedule</h2><p>At each (heading, Tp) the (k, tau) of the "
            "search (or k = 0: off) whose linear limiting Hs is best at every swing limit at "
            "once, "
            + ", ".join(f"{_deg(t):g}" for t in sch.thresholds)
            + " deg: the largest score, the least over the limits of its limit over the best "
            "any candidate reaches there; each limit on the swing's statistic and the rates' "
            f"extremes as the evaluation judges them, on {esc(sch.model)}, with a damping "
            f"ratio of at least {st.design.min_damping_ratio:g}. Torques, strikes and the "
            "crane-tip criteria are not in the linear model: the time-domain runs of "
            "<i>designed</i> check them. Median |design - check| / check of the limits: "
            + (
                f"{summary['design_vs_check_limit_rel_diff']:.3f}, the designed limit within "
                f"the runs' Hs step in {summary['design_within_check_step_pct']:.0f} % of the "
                "cells"
                if "design_vs_check_limit_rel_diff" in summary
                else "none inside the grid"
            )
            + ".</p><table><tr><th>heading</th><th>Tp [s]</th><th>k</th><th>tau [s]</th>"
            "<th>damping ratio</th><th>score</th><th>linear limit [m]</th><th>nonlinear "
            "limit [m]</th></tr>"
        )
        c_d = result.controller_index("designed")
        for j, i in np.ndindex(*sch.gain.shape):
            parts.append(
                f"<tr><td>{heads[j]}</td><td>{g.tp[i]:g}</td><td>{sch.gain[j, i]:g}"
                f"</td><td>{sch.delay[j, i]:g}</td><td>{sch.damping_ratio[j, i]:.3f}"
                f"</td><td>{sch.score[j, i]:.3f}</td><td>{sch.limiting_hs[j, i]:.2f}</td><td>"
                f"{ev.limiting_hs[-1, c_d, j, i]:g}</td></tr>"
            )
        parts.append("</table>")
    parts.append(
        "<h2>Recovery from a large swing</h2><p>Released in a calm sea: the largest "
        "release angle from which every release up to it returns to rest.</p><table>"
        "<tr><th>loop</th><th>k</th><th>tau [s]</th><th>decay [1/s]</th>"
        "<th>largest return [rad]</th><th>the next release</th></tr>"
    )
    for r in result.recovery:
        parts.append(
            f"<tr><td>{esc(r.name)}</td><td>{r.gain:g}</td><td>{r.delay:g}</td><td>"
            f"{r.decay:.4g}</td><td>{r.largest_return:g}</td><td>{esc(r.failure)}"
            "</td></tr>"
        )
    parts.append(
        "</table><h2>Summary</h2><table>"
        + "".join(
            f"<tr><td>operability.{esc(key_name(k))}</td><td>{v:.4g}</td></tr>"
            for k, v in summary.items()
        )
        + "</table></body></html>"
    )
    return write_text(out / "operability.html", "\n".join(parts))


def _windows_html(result: OperabilityResult, t: int) -> str:
    """The weather windows' section (``operability.windows``) at limit t."""
    st, esc = result.study, html.escape
    ww = st.weather_windows
    op, series = ww.operation, ww.series
    first = result.windows[t, 0]
    waits = list(first.p_within)
    alpha = (
        f"alpha {op.alpha:g}"
        if not isinstance(op.alpha, tuple)
        else "alpha from the table " + ", ".join(f"({h:g} m: {a:g})" for h, a in op.alpha)
    )
    heading = (
        f"{op.heading} heading"
        if isinstance(op.heading, str)
        else f"heading {op.heading:g} deg (MSS)"
    )
    rows = "".join(
        f"<tr><td>{esc(c.name)}</td><td>{w.workable_pct:.1f} %</td><td>{w.p_start:.3f}</td>"
        + "".join(f"<td>{w.p_within[h]:.3f}</td>" for h in waits)
        + f"<td>{w.mean_wait_h:.1f}</td><td>{w.windows}</td></tr>"
        for c, w in zip(st.controllers, result.windows[t], strict=True)
    )
    return (
        "<h2>Weather windows</h2><p>An operation of "
        f"{op.duration_h:g} h with {op.contingency_h:g} h contingency (a window of "
        f"T_R = {op.reference_h:g} h, {first.records_per_window} records) over "
        f"{esc(series.source or series.name)}: {series.hs.size} records of "
        f"{series.interval_s / 3600:g} h ({100 * first.coverage:.1f} % present), the limit "
        f"OP_WF = alpha OP_LIM with {esc(alpha)} (DNV-ST-N001 2.6), the {esc(heading)}, at "
        f"{_deg(st.criteria.significant_swing[t]):g} deg. {first.outside_tp_pct:.1f} % of the "
        "records lie at periods beyond the grid's (the limit held at its nearest period). "
        "p_start: the probability that the operation can start at once; p_within: that a "
        "window opens within the wait; the mean wait over the starts that find one.</p>"
        "<table><tr><th>controller</th><th>records workable</th><th>p_start</th>"
        + "".join(f"<th>p_within {h:g} h</th>" for h in waits)
        + "<th>mean wait [h]</th><th>windows</th></tr>"
        + rows
        + "</table>"
    )
