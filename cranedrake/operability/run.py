"""One operability study from its definition to its result: design, run the lanes as a resumable
study, evaluate (``run_operability``).
"""

from __future__ import annotations

import math
import os
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from cranedrake.builders.parts import check_work
from cranedrake.lanes.study import check_scheduler, run_study, study_lock
from cranedrake.operability.design import (
    GainSchedule,
    design_gains,
    feedback_table,
    linear_limiting_hs,
    spectral_inputs,
)
from cranedrake.operability.evaluation import Evaluation, evaluate
from cranedrake.operability.lanes import OperabilityLanes, SelectedLanes
from cranedrake.operability.linear import LinearCompanion, linear_companion
from cranedrake.operability.releases import recovery, recovery_loops
from cranedrake.operability.study import SPECTRAL_POINTS, OperabilityStudy
from cranedrake.params.crane3d import SwingFeedback
from cranedrake.seas import linear

__all__ = ["OperabilityResult", "run_operability"]


@dataclass
class OperabilityResult:
    """A finished study: its evaluation, the linear companion, the gain schedule (None without
    a designed controller), the recovery table, the lanes' statistics and the study's run."""

    study: OperabilityStudy
    evaluation: Evaluation
    companion: LinearCompanion
    schedule: GainSchedule | None
    recovery: list
    stats: np.ndarray
    run: object  # the rounds' cranedrake.lanes.study.StudyResult, in order
    wall_s: float = 0.0
    # (T, C) windows.WindowStats of the study's weather_windows (None: not asked)
    windows: np.ndarray | None = None
    # landing.study.transfer_operability of the study's transfer (None: not asked)
    transfer: dict | None = None

    def column(self, name: str) -> np.ndarray:
        """One statistic of every lane, shaped (controllers, headings, Tp, seeds, Hs)."""
        names = self.study.statistics
        return self.stats.reshape(self.study.shape + (-1,))[..., names.index(name)]

    def controller_index(self, kind: str, name: str | None = None):
        for c, ctrl in enumerate(self.study.controllers):
            if ctrl.kind == kind and (name is None or ctrl.name == name):
                return c
        return None

    def threshold_index(self, degrees: float):
        for t, v in enumerate(self.study.criteria.significant_swing):
            if abs(math.degrees(v) - degrees) < 1e-9:
                return t
        return None

    def stationary_ratio(self, c: int) -> np.ndarray:
        """Controller c's time-domain significant in-plane swing (mean over seeds) over the
        stationary spectral value (``LinearCompanion.spectral`` times Hs), per (heading, Tp,
        Hs) cell run, with no unreachable seed: near 1 where the linear model holds and the
        runs start stationary (``lanes.stationary``); below it from rest with a short
        warm-up."""
        hs = np.asarray(self.study.grid.hs)
        spectral = self.companion.spectral[c][..., None] * hs
        with np.errstate(invalid="ignore"):
            ratio = np.mean(self.column("significant_theta")[c], axis=2) / spectral
        return ratio[np.isfinite(ratio) & (self.evaluation.unreachable[c] == 0)]

    def linear_vs_nonlinear(self) -> np.ndarray:
        """|nonlinear - linear| / linear of each realisation's significant swing at the
        smallest Hs (C, J, I, S), the linear one with the MRU's errors' part
        (``LinearCompanion.at``)."""
        hs0 = self.study.grid.hs[0]
        nl = self.column("significant_theta")[..., 0]
        lin = self.companion.at(hs0)
        return np.abs(nl - lin) / lin


#: The largest study run without being asked: lanes x steps x wave components (the full
#: default study is 2.1e11: about 20 minutes here with its Hs bracketing); the environment's
#: CRANEDRAKE_MAX_STUDY_WORK raises it.
DEFAULT_MAX_STUDY_WORK = 2e12


def max_study_work() -> float:
    """The study work limit: ``CRANEDRAKE_MAX_STUDY_WORK`` if set, else the default."""
    text = os.environ.get("CRANEDRAKE_MAX_STUDY_WORK", "")
    try:
        return float(text) if text.strip() else DEFAULT_MAX_STUDY_WORK
    except ValueError:
        raise ValueError(f"CRANEDRAKE_MAX_STUDY_WORK must be a number; got {text!r}") from None


def check_study_work(study: OperabilityStudy) -> float:
    """Refuse, before any design or run, a study whose runs are each too long
    (``builders.parts.check_work``, CRANEDRAKE_MAX_STEPS) or of more than ``max_study_work()``
    in all (every lane
    of the grid, each of horizon / sample period steps over the grid's wave components: the
    bracketing may run fewer). Returns the work."""
    check_work(study.horizon, study.sample_period)  # each run's steps, as a scenario's
    lanes = float(np.prod(study.shape))
    steps = study.horizon / study.sample_period
    work = lanes * steps * study.grid.components
    if work > max_study_work():
        raise ValueError(
            f"the study would take up to {work:.3g} lane-steps x components ({lanes:.3g} runs "
            f"of {study.horizon:g} s at {study.sample_period:g} s steps, "
            f"{study.grid.components} wave components), over the limit of "
            f"{max_study_work():.3g} (the full default study: 2.1e11): reduce the seeds, the "
            "grid, the duration or the components, or set CRANEDRAKE_MAX_STUDY_WORK to raise it"
        )
    return work


def run_operability(
    study: OperabilityStudy,
    folder,
    scheduler=None,
    workers: int = 2,
    chunk_size: int = 64,
    progress=None,
    echo=None,
    bracket: bool = True,
) -> OperabilityResult:
    """Design the gains, run the lanes as resumable studies in ``folder``
    (``cranedrake.lanes.study.run_study``), bracketing each Tp's limiting Hs (``_bracketed``;
    ``bracket=False`` runs every cell of the grid), and evaluate (module docstring). The
    folder is locked for the run (``study_lock``): a second run on it is refused at once."""
    check_study_work(study)
    check_scheduler(scheduler, workers)  # a bad address or worker count before the design
    with study_lock(folder):
        return _run_operability(
            study, folder, scheduler, workers, chunk_size, progress, echo, bracket
        )


def _run_operability(
    study, folder, scheduler, workers, chunk_size, progress, echo, bracket
) -> OperabilityResult:
    from_start = time.perf_counter()
    say = echo if echo is not None else (lambda message: None)
    fine = spectral_inputs(study, SPECTRAL_POINTS)
    schedule = (
        design_gains(study, fine) if any(c.kind == "designed" for c in study.controllers) else None
    )
    feedbacks = feedback_table(study, schedule)
    lanes = OperabilityLanes(study, feedbacks)
    say(
        f"up to {len(lanes)} runs of {study.horizon:g} s ({study.start} start, "
        f"{study.warmup:g} s warm-up) in {folder}/, each Tp's Hs bracketed ..."
    )
    companion = linear_companion(study, feedbacks, fine, lanes)  # it needs no run
    guess = (
        linear_guess(study, companion.spectral, fine, feedbacks)
        if bracket
        else np.full(study.shape[:3], np.inf)
    )
    stats, ran, rounds = _bracketed(
        study,
        lanes,
        guess,
        folder,
        scheduler,
        workers,
        chunk_size,
        progress,
        say,
    )
    evaluation = evaluate(study, stats, ran)
    ww = study.weather_windows
    windows = (
        None
        if ww is None
        else ww.for_study(evaluation.limiting_hs, study.grid.headings, np.asarray(study.grid.tp))
    )
    rec = recovery(study.crane, recovery_loops(study, schedule))
    transfer = None
    if study.transfer is not None:
        from cranedrake.landing.study import transfer_operability

        say("the transfer: landings and lift-offs on the lighter")
        transfer = transfer_operability(
            study.transfer, study.sea_table, study.grid.headings, study.grid.heading_weights
        )
    return OperabilityResult(
        study=study,
        evaluation=evaluation,
        companion=companion,
        schedule=schedule,
        recovery=rec,
        stats=stats,
        run=rounds,
        wall_s=time.perf_counter() - from_start,
        windows=windows,
        transfer=transfer,
    )


def linear_guess(study: OperabilityStudy, swing_per_m, fine, feedbacks) -> np.ndarray:
    """(C, J, I): each controller's linear limiting Hs at the largest swing limit
    (``design.linear_limiting_hs``) from its linear significant swing per metre of Hs
    (``LinearCompanion.spectral``, the in-plane swing of eq 5.6's loop) and luff rate: where
    the bracketing starts."""
    out = np.zeros(study.shape[:3])
    top = max(study.criteria.significant_swing)
    for c, j, i in np.ndindex(*out.shape):
        fb = feedbacks[c][j][i]
        if isinstance(fb, SwingFeedback):
            fb = fb.luff
        rate = (
            0.0
            if fb is None
            else linear.boom_rate_from_inputs(fine[j][i], study.crane, fb, study.mru)
        )
        out[c, j, i] = float(linear_limiting_hs(study, swing_per_m[c, j, i], rate, top))
    return out


def _bracketed(study, lanes, guess, folder, scheduler, workers, chunk_size, progress, echo=None):
    """Run, for every (controller, heading, Tp), the Hs of the grid from the smallest up to
    the first that fails at the largest swing limit (a cell fails at every smaller limit
    when it fails at the largest), every seed: round 0 up to one step beyond 1.25 x the
    linear guess, each later round doubling the reach of the columns with no failure yet.
    The limiting Hs is then the full grid's, exactly; the cells above the first failure are
    not run (NaN, ``Evaluation.ran``). Each round is a resumable study in its own folder
    (``cranedrake.lanes.study``), its selection a function of the rounds before."""
    shape, hs = study.shape, np.asarray(study.grid.hs)
    n_k = len(hs)
    stats = np.full((int(np.prod(shape)), len(study.statistics)), np.nan)
    ran = np.zeros(shape, dtype=bool)
    reach = np.clip(np.searchsorted(hs, 1.25 * guess) + 2, 1, n_k)  # (C, J, I) cells to run
    done_to = np.zeros(shape[:3], dtype=np.int64)
    runs, index = [], np.arange(stats.shape[0]).reshape(shape)
    k = np.arange(n_k)
    for number in range(n_k + 1):
        cells = (k >= done_to[..., None]) & (k < reach[..., None])  # (C, J, I, K)
        pick = np.broadcast_to(cells[:, :, :, None, :], shape)  # every seed
        if not pick.any():
            break
        selection = index[pick]
        run = run_study(
            SelectedLanes(lanes, selection),
            Path(folder) / f"round{number}",
            study.horizon,
            study.sample_period,
            chunk_size=chunk_size,
            scheduler=scheduler,
            workers=workers,
            progress=progress,
            statistics_from=study.warmup,
            echo=echo,
        )
        stats[selection] = run.result.statistics()
        ran |= pick
        runs.append(run)
        done_to = np.maximum(done_to, reach)
        failed = ~evaluate(study, stats, ran).workable[-1] & ran.all(axis=3)  # (C, J, I, K)
        open_ = ~failed.any(axis=-1) & (reach < n_k)
        reach = np.where(open_, np.minimum(2 * reach, n_k), reach)
    return stats, ran, runs
