"""One operability study from its definition to its result: design, run the lanes as a resumable
study, evaluate (``run_operability``).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from cranedrake.lanes.study import run_study
from cranedrake.operability.design import (
    GainSchedule,
    design_gains,
    feedback_table,
    spectral_inputs,
)
from cranedrake.operability.evaluation import Evaluation, evaluate
from cranedrake.operability.lanes import OperabilityLanes
from cranedrake.operability.linear import LinearCompanion, linear_companion
from cranedrake.operability.releases import recovery, recovery_loops
from cranedrake.operability.study import SPECTRAL_POINTS, OperabilityStudy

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
    run: object  # cranedrake.lanes.study.StudyResult
    wall_s: float = 0.0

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
        """Controller c's time-domain significant swing (mean over seeds) over the stationary
        spectral value (``LinearCompanion.spectral`` times Hs), per (heading, Tp, Hs) cell
        with no unreachable seed: near 1 where the linear model holds and the runs start
        stationary (``lanes.stationary``); below it from rest with a short warm-up."""
        hs = np.asarray(self.study.grid.hs)
        spectral = self.companion.spectral[c][..., None] * hs
        ratio = self.evaluation.sig_mean[c] / spectral
        return ratio[np.isfinite(ratio) & (self.evaluation.unreachable[c] == 0)]

    def linear_vs_nonlinear(self) -> np.ndarray:
        """|nonlinear - linear| / linear of each realisation's significant swing at the
        smallest Hs (C, J, I, S)."""
        hs0 = self.study.grid.hs[0]
        nl = self.column("significant_theta")[..., 0]
        lin = self.companion.same_realisation * hs0
        return np.abs(nl - lin) / lin


def run_operability(
    study: OperabilityStudy,
    folder,
    scheduler=None,
    workers: int = 2,
    chunk_size: int = 64,
    progress=None,
    echo=None,
) -> OperabilityResult:
    """Design the gains, run every lane as a resumable study in ``folder``
    (``cranedrake.lanes.study.run_study``), and evaluate (module docstring)."""
    from_start = time.perf_counter()
    say = echo if echo is not None else (lambda message: None)
    fine = spectral_inputs(study, SPECTRAL_POINTS)
    schedule = (
        design_gains(study, fine) if any(c.kind == "designed" for c in study.controllers) else None
    )
    feedbacks = feedback_table(study, schedule)
    lanes = OperabilityLanes(study, feedbacks)
    say(f"{len(lanes)} runs of {study.horizon:g} s ({study.warmup:g} s warm-up) in {folder}/ ...")
    run = run_study(
        lanes,
        folder,
        study.horizon,
        study.sample_period,
        chunk_size=chunk_size,
        scheduler=scheduler,
        workers=workers,
        progress=progress,
        statistics_from=study.warmup,
    )
    stats = run.result.statistics()
    evaluation = evaluate(study, stats)
    companion = linear_companion(study, feedbacks, fine, lanes)
    rec = recovery(study.crane, recovery_loops(study, schedule))
    return OperabilityResult(
        study=study,
        evaluation=evaluation,
        companion=companion,
        schedule=schedule,
        recovery=rec,
        stats=stats,
        run=run,
        wall_s=time.perf_counter() - from_start,
    )
