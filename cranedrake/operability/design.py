"""The gain design: for each (heading, Tp), the (k, tau) with the largest linear limiting Hs among
those with enough damping (``design_gains``), and the table of every controller's feedback per
cell (``feedback_table``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from cranedrake import stability
from cranedrake.operability.evaluation import swing_extreme
from cranedrake.operability.study import SPECTRAL_POINTS, OperabilityStudy
from cranedrake.params import DelayedFeedback
from cranedrake.params.crane3d import SwingFeedback
from cranedrake.seas import linear

__all__ = [
    "GainSchedule",
    "spectral_inputs",
    "linear_limiting_hs",
    "design_gains",
    "feedback_table",
]


@dataclass
class GainSchedule:
    """The designed gains per (heading, Tp): k (0: the controller off, the boom fixed), tau
    [s], the damping ratio of the rightmost root, the linear significant swing and luff rate
    per metre of Hs, and the linear limiting Hs [m] at the design's threshold ``threshold``
    [rad]. ``tradeoff`` [m]: for each candidate k (``candidates_k``, 0 first) its best linear
    limiting Hs over the delays searched at each (heading, Tp) (NaN: no delay met the damping
    margin)."""

    gain: np.ndarray  # (headings, Tp)
    delay: np.ndarray
    damping_ratio: np.ndarray
    swing_per_m: np.ndarray
    rate_per_m: np.ndarray
    limiting_hs: np.ndarray
    threshold: float
    candidates_k: np.ndarray
    tradeoff: np.ndarray  # (k candidates, headings, Tp)


#: Directions of a short-crested sea's spectral estimates: 5 deg steps (the trapezoid rule on
#: the smooth, periodic cos-2s spreading converges fast: against 181 directions on each Tp's
#: own band, the default study's estimates moved by 0.05-0.2 %).
DIRECTIONS = 73


def spectral_inputs(study: OperabilityStudy, points: int) -> list:
    """``seas.linear.spectral_inputs`` per (heading, Tp) at Hs = 1 m. The RAOs and the
    directions depend on the heading, not on Tp: per heading they are evaluated once, on one
    frequency grid over every Tp's band with the finest spacing any band gets from
    ``points`` (``linear.with_sea`` gives each Tp its density)."""
    g = study.grid
    out = []
    for head in g.headings:
        seas = [g.sea(1.0, tp, head, 0) for tp in g.tp]
        bands = [sea.frequency_band() for sea in seas]
        lo, hi = min(b[0] for b in bands), max(b[1] for b in bands)
        step = min((b[1] - b[0]) / (points - 1) for b in bands)
        w = np.linspace(lo, hi, int(math.ceil((hi - lo) / step)) + 1)
        base = linear.spectral_inputs(
            seas[0],
            study.rao,
            study.crane_position,
            study.speed,
            directions=DIRECTIONS,
            slew=study.slew,
            omega=w,
        )
        out.append([linear.with_sea(base, sea) for sea in seas])
    return out


def linear_limiting_hs(study: OperabilityStudy, swing_per_m, rate_per_m, threshold: float):
    """The Hs at which the linear swing (its significant value, or with ``swing_statistic:
    extreme`` its extreme over the exposure, as the evaluation bounds it) reaches
    ``threshold`` or, when the study
    has a luff rate criterion, the linear luff rate's extreme over the exposure
    (``evaluation.swing_extreme``: narrow-banded about the pendulum's period) reaches it
    (both grow in proportion to Hs)."""
    swing = np.asarray(swing_per_m, dtype=float)
    if study.criteria.swing_statistic == "extreme":
        swing = swing_extreme(study, swing)  # the statistic the evaluation bounds
    with np.errstate(divide="ignore"):
        lim = threshold / swing
        if study.criteria.luff_rate is not None:
            peak = swing_extreme(study, rate_per_m)
            lim = np.minimum(lim, study.criteria.luff_rate / peak)
    return lim


def design_gains(
    study: OperabilityStudy, fine=None, threshold: float | None = None
) -> GainSchedule:
    """The gain schedule (module docstring): at each (heading, Tp), of k = 0 (off) and every
    (k, tau) of the search whose damping ratio meets the margin, the one with the largest
    linear limiting Hs at ``threshold`` (default: the largest significant-swing limit).
    ``fine``: ``spectral_inputs(study, SPECTRAL_POINTS)`` if already made."""
    d, g, c = study.design, study.grid, study.crane.cargo
    h = study.sample_period
    threshold = max(study.criteria.significant_swing) if threshold is None else threshold
    fine = spectral_inputs(study, SPECTRAL_POINTS) if fine is None else fine
    inputs = spectral_inputs(study, d.points)
    delays = np.unique(np.maximum(1, np.round(np.array(d.delay_fractions) * c.period / h)) * h)
    ks = np.array(d.gains)
    ratio = stability.damping_map(
        ks, delays + h / 2, c.natural_frequency, c.damping
    ).damping_ratio  # (k, tau)
    shape = (len(g.headings), len(g.tp))
    off = np.array(
        [
            [linear.significant_from_inputs(fine[j][i], study.crane, None) for i in range(shape[1])]
            for j in range(shape[0])
        ]
    )
    best = dict(
        gain=np.zeros(shape),
        delay=np.zeros(shape),
        damping_ratio=np.full(shape, np.nan),
        swing_per_m=off,
        rate_per_m=np.zeros(shape),
        limiting_hs=linear_limiting_hs(study, off, 0.0, threshold),
    )
    tradeoff = np.full((ks.size + 1,) + shape, np.nan)
    tradeoff[0] = best["limiting_hs"]
    for a, k in enumerate(ks):
        for b, tau in enumerate(delays):
            if not ratio[a, b] >= d.min_damping_ratio:
                continue
            fb = DelayedFeedback(float(k), float(tau), h)
            for j, i in np.ndindex(*shape):
                sw = linear.significant_from_inputs(inputs[j][i], study.crane, fb)
                rt = linear.boom_rate_from_inputs(inputs[j][i], study.crane, fb)
                lim = float(linear_limiting_hs(study, sw, rt, threshold))
                if not lim <= tradeoff[a + 1, j, i]:  # NaN or larger: keep the larger
                    tradeoff[a + 1, j, i] = lim
                if lim > best["limiting_hs"][j, i]:
                    best["limiting_hs"][j, i], best["swing_per_m"][j, i] = lim, sw
                    best["rate_per_m"][j, i] = rt
                    best["gain"][j, i], best["delay"][j, i] = k, tau
                    best["damping_ratio"][j, i] = ratio[a, b]
    return GainSchedule(
        threshold=threshold, candidates_k=np.concatenate([[0.0], ks]), tradeoff=tradeoff, **best
    )


def feedback_table(study: OperabilityStudy, schedule: GainSchedule | None):
    """feedbacks[c][j][i] for ``OperabilityLanes`` (module docstring)."""
    h = study.sample_period
    g = study.grid
    table = []
    for ctrl in study.controllers:
        rows = []
        for j in range(len(g.headings)):
            row = []
            for i in range(len(g.tp)):
                if ctrl.kind == "none":
                    luff = None
                elif ctrl.kind == "delayed_feedback":
                    luff = DelayedFeedback(ctrl.gain, ctrl.delay, h)
                elif schedule.gain[j, i] == 0.0:  # the design switched the controller off
                    luff = None
                else:
                    luff = DelayedFeedback(
                        float(schedule.gain[j, i]), float(schedule.delay[j, i]), h
                    )
                if study.crane3d is None:
                    row.append(luff)
                    continue
                slew = (
                    None
                    if ctrl.slew_gain is None
                    else DelayedFeedback(ctrl.slew_gain, ctrl.slew_delay, h)
                )
                if ctrl.kind == "designed" and slew is None:
                    slew = luff  # eq 5.6 holds for the out-of-plane swing as for the in-plane
                row.append(None if luff is None and slew is None else SwingFeedback(luff, slew))
            rows.append(row)
        table.append(rows)
    return table


# -- evaluation ------------------------------------------------------------------------------
