"""The gain design: for each (heading, Tp), the (k, tau) with the largest linear limiting Hs among
those with enough damping (``design_gains``), and the table of every controller's feedback per
cell (``feedback_table``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from cranedrake import stability
from cranedrake.operability.evaluation import limit_at, swing_extreme
from cranedrake.operability.study import SPECTRAL_POINTS, OperabilityStudy
from cranedrake.params import DelayedFeedback
from cranedrake.params.crane3d import SwingFeedback
from cranedrake.params.mru import CHANNEL_KINDS, mru_transfer
from cranedrake.seas import linear
from cranedrake.seas.rao import DOFS

__all__ = [
    "GainSchedule",
    "spectral_inputs",
    "linear_limiting_hs",
    "design_gains",
    "feedback_table",
    "candidate_responses",
    "required_rates",
    "sea_state_rates",
]


@dataclass
class GainSchedule:
    """The designed gains per (heading, Tp): k (0: the controller off, the boom fixed), tau
    [s], the damping ratio of the rightmost root, the linear significant swing (the swing
    vector's in 3-D) and luff rate per metre of Hs, and the linear limiting Hs [m] at each
    swing limit of ``thresholds`` [rad] (``limiting_hs_by_threshold``, T first) and at the
    largest, ``threshold`` (``limiting_hs``). ``score``: the least, over the limits, of the
    chosen gains' limiting Hs over the best any candidate reaches at that limit (1: the best
    at every limit at once; module docstring). ``tradeoff`` [m]: for each candidate k
    (``candidates_k``, 0 first) its best linear limiting Hs at the largest limit over the
    delays searched at each (heading, Tp), on the design's model (NaN: no delay met the
    damping margin).
    ``model``: what the chosen limits were computed on (eq 5.6's loop, or in 3-D each
    candidate's linearised 3-D lane)."""

    gain: np.ndarray  # (headings, Tp)
    delay: np.ndarray
    damping_ratio: np.ndarray
    swing_per_m: np.ndarray
    rate_per_m: np.ndarray
    limiting_hs: np.ndarray
    threshold: float
    candidates_k: np.ndarray
    tradeoff: np.ndarray  # (k candidates, headings, Tp)
    thresholds: tuple = ()
    limiting_hs_by_threshold: np.ndarray | None = None  # (T, headings, Tp)
    score: np.ndarray | None = None  # (headings, Tp)
    model: str = "eq 5.6"
    # the cancellation weight w chosen per (heading, Tp) (None: 1 everywhere), and whether
    # the designed law cancels the ship's translation (``Design``)
    cancellation: np.ndarray | None = None
    cancel_translation: bool = False
    # the crane maker's question (``required_rates``): per limit of ``thresholds`` and Hs of
    # the grid, the luff and slew rate [rad/s] the best candidate needs, (T, K, 2, J, I); per
    # row of the study's sea-state table (``sea_state_rates``), (T, R, 2, J)
    required_rates: np.ndarray | None = None
    required_rates_by_sea_state: np.ndarray | None = None

    def feedback(self, j: int, i: int, h: float) -> DelayedFeedback:
        """The designed law at (heading j, Tp i), sampled every ``h`` (its gain not 0)."""
        w = 1.0 if self.cancellation is None else float(self.cancellation[j, i])
        return DelayedFeedback(
            float(self.gain[j, i]), float(self.delay[j, i]), h, w, self.cancel_translation
        )


#: Directions of a short-crested sea's spectral estimates: 5 deg steps (the trapezoid rule on
#: the smooth, periodic cos-2s spreading converges fast: against 181 directions on each Tp's
#: own band, the default study's estimates moved by 0.05-0.2 %).
DIRECTIONS = 73


#: The resonant patch of the 3-D design's grid (``spectral_inputs`` with ``resonant``): the
#: pendulum's frequency +- this fraction of it, on this many points (a spacing of 5e-5 w0,
#: some 30 points over the half-width mu = 1e-3 1/s of the uncontrolled resonance).
RESONANT_BAND, RESONANT_POINTS = 0.05, 2001


def spectral_inputs(
    study: OperabilityStudy, points: int, all_dofs: bool = False, resonant: bool = False
) -> list:
    """``seas.linear.spectral_inputs`` per (heading, Tp) at Hs = 1 m. The RAOs and the
    directions depend on the heading, not on Tp: per heading they are evaluated once, on one
    frequency grid over every Tp's band with the finest spacing any band gets from
    ``points`` (``linear.with_sea`` gives each Tp its density). ``all_dofs``: every motion's
    RAOs kept (the 3-D design); ``resonant``: the grid refined about the pendulum's frequency
    (``RESONANT_BAND``), where the uncontrolled crane's sharp resonance lies, instead of a
    uniformly fine one."""
    g = study.grid
    out = []
    w0 = study.crane.cargo.natural_frequency
    for head in g.headings:
        seas = [g.sea(1.0, tp, head, 0) for tp in g.tp]
        bands = [sea.frequency_band() for sea in seas]
        lo, hi = min(b[0] for b in bands), max(b[1] for b in bands)
        step = min((b[1] - b[0]) / (points - 1) for b in bands)
        w = np.linspace(lo, hi, int(math.ceil((hi - lo) / step)) + 1)
        if resonant:
            patch = np.linspace(1 - RESONANT_BAND, 1 + RESONANT_BAND, RESONANT_POINTS) * w0
            w = np.union1d(w, patch[(patch > lo) & (patch < hi)])
        base = linear.spectral_inputs(
            seas[0],
            study.rao,
            study.crane_position,
            study.speed,
            directions=DIRECTIONS,
            slew=study.slew,
            omega=w,
            all_dofs=all_dofs,
        )
        out.append([linear.with_sea(base, sea) for sea in seas])
    return out


def rate_limits(study: OperabilityStudy) -> tuple:
    """(luff, slew) rate limits [rad/s] the design and the evaluation judge the rates' extremes
    against: the planar crane's luff-rate criterion (no slew); the 3-D crane's drives' limits
    (the criterion's, where the study file gives one: ``operability.file``). None: no limit."""
    if study.crane3d is None:
        return study.criteria.luff_rate, None
    lim = study.crane3d.limits
    return tuple(None if math.isinf(v) else v for v in (lim.luff_rate, lim.slew_rate))


def linear_limiting_hs(
    study: OperabilityStudy, swing_per_m, rate_per_m, threshold: float, slew_rate_per_m=0.0
):
    """The Hs at which the first of the study's swing and rate criteria is reached by the
    linear response (every one grows in proportion to Hs), on the statistics the evaluation
    judges: the swing's significant value or, with ``swing_statistic: extreme``, its extreme
    over the exposure against ``threshold``; the swing's extreme against ``max_swing`` and,
    through l sin, ``max_excursion``; the luff (and slew) rate's extreme over the exposure
    (``evaluation.swing_extreme``: narrow-banded about the pendulum's period) against its
    limit (``rate_limits``). Torques, strikes and the crane-tip criteria are not in the
    linear model: the time-domain runs judge them."""
    cr = study.criteria
    swing = np.asarray(swing_per_m, dtype=float)
    extreme = swing_extreme(study, swing)
    bounded = extreme if cr.swing_statistic == "extreme" else swing
    with np.errstate(divide="ignore"):
        lim = threshold / bounded
        if cr.max_swing is not None:
            lim = np.minimum(lim, cr.max_swing / extreme)
        if cr.max_excursion is not None:
            reach = min(1.0, cr.max_excursion / study.crane.cargo.cable_length)
            lim = np.minimum(lim, math.asin(reach) / extreme)
        for limit, rate in zip(rate_limits(study), (rate_per_m, slew_rate_per_m), strict=True):
            if limit is not None:
                lim = np.minimum(lim, limit / swing_extreme(study, np.asarray(rate, float)))
    return lim


def _score(lims: np.ndarray) -> np.ndarray:
    """(candidates, J, I): each candidate's least, over the limits, of its limiting Hs over the
    best any candidate reaches there (``lims`` (candidates, T, J, I), NaN: not a candidate)."""
    best = np.nanmax(lims, axis=0, keepdims=True)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(best > 0, lims / best, 1.0)
    return np.min(np.where(np.isnan(lims), -np.inf, ratio), axis=1)


def _choose(score: np.ndarray, lims: np.ndarray) -> np.ndarray:
    """(J, I): the candidate with the best score, ties to the larger sum of its limits."""
    total = np.nansum(np.nan_to_num(lims, nan=0.0), axis=1)
    key = score + 1e-9 * total / max(float(np.max(total)), 1e-12)
    return np.argmax(key, axis=0)


def _lane3d_responses(study: OperabilityStudy, feedback, linearizations: dict, mru=None):
    """transfer(w) -> (points, 4, 6): the linearised 3-D lane's (theta, phi_c, slew rate,
    luff rate) per unit of each motion (``lanes.stationary.lane_linearization`` of the very
    flow the runs step), the delay lines included, under ``feedback`` (a DelayedFeedback on
    both planes, as the designed controller applies it; None: uncontrolled), the laws reading
    the motion through ``mru`` (the flow's measured rows folded onto the true ones by the
    MRU's transfer, ``params.mru.mru_transfer``). The flow does not depend on the delay (a
    line's sample is its input), so ``linearizations`` keeps one per gain (and weight) and
    each delay sets its lines' lengths."""
    from cranedrake.lanes import crane3d as lanes3d
    from cranedrake.lanes import stationary
    from cranedrake.lanes.crane3d_inputs import _MOTION, Lane3d, prepare
    from cranedrake.seas.ship_motion import calm

    key = None
    if feedback is not None:
        key = (feedback.gain, feedback.cancellation, feedback.cancel_translation, mru)
    if key not in linearizations:
        fb = None if feedback is None else SwingFeedback(feedback, feedback)
        linearizations[key] = stationary.lane_linearization(
            Lane3d(study.crane3d, calm(), fb, mru=mru),
            prepare,
            lanes3d._flow,
            lanes3d.FLOW_ROWS,
            lanes3d._lines,
        )
    lin = linearizations[key]
    if feedback is not None:
        n = feedback.delay_steps
        lin = replace(lin, lines=tuple((i, r, n) for i, r, _ in lin.lines))
    rows = [2, 3, 4, 5]
    h = study.sample_period

    def transfer(w):
        t = stationary.transfer(lin, w, h)[:, rows, :]  # (points, 4, 12): true, measured
        out = np.zeros((t.shape[0], len(rows), 6), dtype=complex)
        for j, dof in enumerate(_MOTION):
            sensor = mru_transfer(w, CHANNEL_KINDS[DOFS[dof]], mru)  # (points,)
            out[:, :, dof] = t[:, :, j] + t[:, :, 6 + j] * sensor[:, None]
        return out

    return transfer


def candidate_responses(study: OperabilityStudy, fine=None):
    """The design's candidates and their linear responses per metre of Hs (``design_gains``):
    (cands, the gains searched, (swing, luff rate, slew rate) each (candidates, J, I), the
    model's name). Candidate 0 is the controller off; then every (k, tau) meeting the damping
    margin at every cancellation weight w of the search, each (k, tau, damping ratio, w)."""
    d, c = study.design, study.crane.cargo
    h = study.sample_period
    in_3d = study.crane3d is not None
    if in_3d:  # each candidate on a coarse grid, the controller off refined at resonance
        inputs = spectral_inputs(study, d.points_3d, all_dofs=True)
        fine = spectral_inputs(study, d.points_3d, all_dofs=True, resonant=True)
    else:
        inputs = spectral_inputs(study, d.points)
        fine = spectral_inputs(study, SPECTRAL_POINTS) if fine is None else fine
    delays = np.unique(np.maximum(1, np.round(np.array(d.delay_fractions) * c.period / h)) * h)
    ks = np.array(d.gains)
    ratio = stability.damping_map(
        ks, delays + h / 2, c.natural_frequency, c.damping
    ).damping_ratio  # (k, tau)
    # Candidates: 0 the controller off, then every (k, tau) meeting the margin, at every
    # cancellation weight w (feedforward: eq 5.6's roots do not depend on it).
    cands = [(0.0, 0.0, math.nan, 1.0)] + [
        (float(k), float(tau), float(ratio[a, b]), w)
        for w in d.cancellations
        for a, k in enumerate(ks)
        for b, tau in enumerate(delays)
        if ratio[a, b] >= d.min_damping_ratio
    ]
    judge, model = (_judge_in_3d, "3-D lane linearisation") if in_3d else (_judge_planar, "eq 5.6")
    return cands, ks, judge(study, inputs, fine, cands), model


def required_rates(study: OperabilityStudy, hs, threshold: float, responses=None):
    """The crane maker's question on the linear model: at each (heading, Tp) and the wave
    heights ``hs`` [m] (one per Tp, or one for all), the least luff rate and slew rate
    [rad/s] (their extremes over the exposure, as the evaluation judges them) of any
    candidate of the design whose swing meets ``threshold`` [rad] there, the drives' limits
    left out: what a drive needs for the cell to be workable with the best of the family.
    Returns (luff, slew), each (J, I), NaN where no candidate meets the swing limit.
    ``responses``: ``candidate_responses(study)`` if already made."""
    _, _, (sw, rt, slew), _ = candidate_responses(study) if responses is None else responses
    cr = study.criteria
    hs = np.broadcast_to(np.asarray(hs, dtype=float), sw.shape[2:])
    swing = swing_extreme(study, sw * hs) if cr.swing_statistic == "extreme" else sw * hs
    meets = swing <= threshold
    luff = np.where(meets, swing_extreme(study, rt * hs), np.inf).min(axis=0)
    slew_need = np.where(meets, swing_extreme(study, slew * hs), np.inf).min(axis=0)
    return np.where(np.isfinite(luff), luff, np.nan), np.where(
        np.isfinite(slew_need), slew_need, np.nan
    )


def sea_state_rates(study: OperabilityStudy, limits, responses=None) -> np.ndarray:
    """(T, R, 2, J): per swing limit of ``limits`` [rad] and row of the study's sea-state
    table, the luff and slew rate [rad/s] the best candidate of the design needs for that sea
    state to be workable at each heading (``required_rates``): at the row's top Hs (the whole
    band workable) and its Tp, read along the grid's periods as the table reads the limiting
    Hs (``evaluation.limit_at``; held at the grid's ends). NaN: no candidate meets the limit."""
    responses = candidate_responses(study) if responses is None else responses
    table, g = study.sea_table, study.grid
    out = np.full((len(limits), len(table.labels), 2, len(g.headings)), np.nan)
    for a, t in enumerate(limits):
        for row, (hs, tp) in enumerate(zip(table.hs_max, table.tp, strict=True)):
            needs = required_rates(study, float(hs), t, responses)  # (luff, slew), each (J, I)
            for axis, need in enumerate(needs):
                for j in range(len(g.headings)):
                    out[a, row, axis, j] = limit_at(g.tp, need[j], float(tp))
    return out


def design_gains(
    study: OperabilityStudy, fine=None, threshold: float | None = None
) -> GainSchedule:
    """The gain schedule (module docstring): at each (heading, Tp), of k = 0 (off) and every
    (k, tau) of the search whose damping ratio meets the margin, the one whose linear
    limiting Hs is best at every swing limit of the study at once (the largest ``score``, the
    least over the limits of its limit over the best reached there; ties to the larger
    limits), each limit on every criterion ``linear_limiting_hs`` knows. ``threshold``: judge
    at that limit alone. Planar: eq 5.6's loop (``seas.linear``). 3-D: each candidate's
    linearised 3-D lane (the swing vector, the luff and the slew rates;
    ``_lane3d_responses``); the tradeoff on the same model. ``fine`` (planar):
    ``spectral_inputs(study, SPECTRAL_POINTS)`` if already made; the 3-D design makes its own
    grids (``Design.points_3d``, refined at the resonance for the controller off)."""
    limits = tuple(study.criteria.significant_swing) if threshold is None else (threshold,)
    responses = candidate_responses(study, fine)
    cands, ks, (sw, rt, slew), model = responses
    shape = (len(study.grid.headings), len(study.grid.tp))
    needs = np.array(
        [[required_rates(study, hs, t, responses) for hs in study.grid.hs] for t in limits]
    )
    by_sea_state = sea_state_rates(study, limits, responses)
    lims = np.stack([linear_limiting_hs(study, sw, rt, t, slew) for t in limits], axis=1)
    score = _score(lims)
    top = int(np.argmax(limits))
    tradeoff = np.full((ks.size + 1,) + shape, np.nan)
    tradeoff[0] = lims[0, top]
    for m, (k, _, _, _) in enumerate(cands[1:], start=1):
        a = int(np.argmin(np.abs(ks - k)))
        tradeoff[a + 1] = np.fmax(tradeoff[a + 1], lims[m, top])
    pick = _choose(score, lims)
    jj, ii = np.indices(shape)
    chosen = lims[pick, :, jj, ii]  # (J, I, T)
    return GainSchedule(
        gain=np.array([cands[m][0] for m in pick.ravel()]).reshape(shape),
        delay=np.array([cands[m][1] for m in pick.ravel()]).reshape(shape),
        damping_ratio=np.array([cands[m][2] for m in pick.ravel()]).reshape(shape),
        swing_per_m=sw[pick, jj, ii],
        rate_per_m=rt[pick, jj, ii],
        limiting_hs=chosen[..., top],
        threshold=float(limits[top]),
        candidates_k=np.concatenate([[0.0], ks]),
        tradeoff=tradeoff,
        thresholds=tuple(float(t) for t in limits),
        limiting_hs_by_threshold=np.moveaxis(chosen, -1, 0),
        score=score[pick, jj, ii],
        model=model,
        cancellation=np.array([cands[m][3] for m in pick.ravel()]).reshape(shape),
        cancel_translation=study.design.cancel_translation,
        required_rates=needs,
        required_rates_by_sea_state=by_sea_state,
    )


def _candidate_laws(study, cands) -> list:
    """The candidates' laws (``design_gains``): None for the controller off, then each
    (k, tau, w) with the design's ``cancel_translation``, sampled at the study's period."""
    h, translation = study.sample_period, study.design.cancel_translation
    return [None] + [DelayedFeedback(k, tau, h, w, translation) for k, tau, _, w in cands[1:]]


def _judge_planar(study, inputs, fine, cands):
    """The planar design's linear responses (``design_gains``): every candidate on eq 5.6's
    loop (``seas.linear``), the controller off on ``fine`` (its sharp resonance resolved).
    Returns (swing, luff rate, slew rate: none) per candidate, per metre of Hs."""
    n, shape = len(cands), (len(study.grid.headings), len(study.grid.tp))
    sw, rt = np.zeros((n,) + shape), np.zeros((n,) + shape)
    crane, mru = study.crane, study.mru
    for m, fb in enumerate(_candidate_laws(study, cands)):
        for j in range(shape[0]):  # a heading's periods share one power (linear.with_sea)
            sw[m, j] = linear.significant_over_seas(
                (fine if m == 0 else inputs)[j],
                lambda w, fb=fb: linear.swing_transfer(w, crane, fb, mru),
            )
            if m:
                rt[m, j] = linear.significant_over_seas(
                    inputs[j], lambda w, fb=fb: linear.boom_rate_transfer(w, crane, fb, mru)
                )
    return sw, rt, np.zeros_like(sw)


def _judge_in_3d(study, inputs, fine, cands):
    """The 3-D design's linear responses (``design_gains``): every candidate on its
    linearised 3-D lane, the controller off on ``fine`` (its sharp resonance resolved).
    Returns (swing vector, luff rate, slew rate) per candidate, per metre of Hs."""
    n, shape = len(cands), (len(study.grid.headings), len(study.grid.tp))
    sw, rt, slew = np.zeros((n,) + shape), np.zeros((n,) + shape), np.zeros((n,) + shape)
    linearizations: dict = {}
    for m, fb in enumerate(_candidate_laws(study, cands)):
        transfer = _lane3d_responses(study, fb, linearizations, study.mru)
        for j in range(shape[0]):  # every period of the heading at once (one power)
            theta, phi, slew[m, j], rt[m, j] = linear.significants_from_transfer(
                (fine if m == 0 else inputs)[j], transfer
            ).T
            sw[m, j] = np.hypot(theta, phi)
    return sw, rt, slew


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
                    luff = DelayedFeedback(
                        ctrl.gain,
                        ctrl.delay,
                        h,
                        ctrl.cancellation,
                        ctrl.cancel_translation,
                    )
                elif schedule.gain[j, i] == 0.0:  # the design switched the controller off
                    luff = None
                else:
                    luff = schedule.feedback(j, i, h)
                if study.crane3d is None:
                    row.append(luff)
                    continue
                slew = (
                    None
                    if ctrl.slew_gain is None
                    else DelayedFeedback(
                        ctrl.slew_gain,
                        ctrl.slew_delay,
                        h,
                        ctrl.cancellation,
                        ctrl.cancel_translation,
                    )
                )
                if ctrl.kind == "designed" and slew is None:
                    slew = luff  # eq 5.6 holds for the out-of-plane swing as for the in-plane
                row.append(
                    None
                    if luff is None and slew is None
                    else SwingFeedback(luff, slew, saturation_aware=ctrl.saturation_aware)
                )
            rows.append(row)
        table.append(rows)
    return table


# -- evaluation ------------------------------------------------------------------------------
