"""Recovery from a release in a calm sea: the largest theta_0 from which the nonlinear loop
returns to rest, for each loop as designed and moved near its stability boundary
(``recovery``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from cranedrake import stability
from cranedrake.lanes import planar as lanes2d
from cranedrake.operability.design import GainSchedule
from cranedrake.operability.study import OperabilityStudy
from cranedrake.params import Crane, DelayedFeedback, require
from cranedrake.seas.ship_motion import calm

__all__ = ["Recovery", "near_boundary", "recovery", "recovery_loops"]


@dataclass
class Recovery:
    """Per tested loop: its name, k, tau [s], decay rate -Re(s) [1/s] of eq 5.6's rightmost
    root (tau + h/2), and the largest release angle from which every release up to it
    returned to rest [rad] (``largest_return``), and why the next one did not."""

    name: str
    gain: float
    delay: float
    decay: float
    largest_return: float
    failure: str


def _decay(crane: Crane, k: float, tau: float, h: float) -> float:
    c = crane.cargo
    return -stability.rightmost_root(k, tau + h / 2, c.natural_frequency, c.damping).real


def near_boundary(crane: Crane, fb: DelayedFeedback, fraction: float = 0.1) -> DelayedFeedback:
    """The same k with tau moved towards its first unstable delay until the decay rate is
    ``fraction`` of the nominal one (bisection on whole sample periods)."""
    c, h = crane.cargo, fb.sample_period
    nominal = _decay(crane, fb.gain, fb.delay, h)
    target = fraction * nominal
    tau_b = (
        stability.first_instability_delay(fb.gain, c.natural_frequency, c.damping, 2.0 * c.period)
        - h / 2
    )
    lo, hi = fb.delay, max(tau_b, fb.delay + h)
    while hi - lo > 1.5 * h:  # decay(lo) > target >= decay(hi)
        mid = round(0.5 * (lo + hi) / h) * h
        if _decay(crane, fb.gain, mid, h) > target:
            lo = mid
        else:
            hi = mid
    return DelayedFeedback(fb.gain, round(lo / h) * h, h)


def recovery(
    crane: Crane, loops, angles=None, tail: float = 120.0, settle_decays: float = 6.0
) -> list:
    """For each (name, DelayedFeedback) of ``loops``: released in a calm sea from each angle
    of ``angles`` [rad] (default 0.05 to 1.5 rad), does the loop return to rest? Each loop
    runs for ``settle_decays`` e-foldings of its linear decay (at least 600 s) and ``tail``
    seconds more; returned means the largest swing over the tail is below 2 % of the release
    (the linear loop's would be e^-6 = 0.25 %), with no strike and the tip within reach
    (module docstring)."""
    angles = np.round(np.arange(0.05, 1.5001, 0.05), 6) if angles is None else np.asarray(angles)
    out = []
    for name, fb in loops:
        h = fb.sample_period
        decay = _decay(crane, fb.gain, fb.delay, h)
        require(decay > 0, f"recovery of {name}", "a stable loop (eq 5.6)", decay)
        horizon = math.ceil((max(600.0, settle_decays / decay) + tail) / h) * h
        lanes = [lanes2d.Lane(crane, calm(), fb, theta0=float(a)) for a in angles]
        res = lanes2d.run_batch(lanes, horizon, statistics_from=horizon - tail)
        row, hit = res.peak_theta, np.isfinite(res.strike_time)
        returned = np.isfinite(row) & (row < 0.02 * angles) & ~hit
        n = int(np.argmin(returned)) if not returned.all() else angles.size
        largest = float(angles[n - 1]) if n > 0 else 0.0
        if n == angles.size:
            why = f"returned from every release up to {angles[-1]:g} rad"
        elif not np.isfinite(row[n]):
            why = f"at {angles[n]:g} rad the law asked for a tip beyond the boom's reach"
        elif hit[n]:
            why = f"at {angles[n]:g} rad the cargo struck the boom"
        else:
            why = f"at {angles[n]:g} rad the swing was still {row[n]:.3g} rad after {horizon:g} s"
        out.append(Recovery(name, fb.gain, fb.delay, decay, largest, why))
    return out


# -- the whole study -------------------------------------------------------------------------


def recovery_loops(study: OperabilityStudy, schedule: GainSchedule | None) -> list:
    """The loops of the recovery question: each fixed-gain controller of the study and the
    designed one at the Tp nearest 10 s of the first heading, each as it is and near its
    stability boundary (``near_boundary``)."""
    h = study.sample_period
    loops = []
    for ctrl in study.controllers:
        if ctrl.kind == "delayed_feedback":
            loops.append((ctrl.name, DelayedFeedback(ctrl.gain, ctrl.delay, h)))
        elif ctrl.kind == "designed" and schedule is not None:
            i = int(np.argmin(np.abs(np.array(study.grid.tp) - 10.0)))
            if schedule.gain[0, i] != 0.0:
                loops.append(
                    (
                        f"{ctrl.name} (Tp {study.grid.tp[i]:g} s)",
                        DelayedFeedback(float(schedule.gain[0, i]), float(schedule.delay[0, i]), h),
                    )
                )
    loops += [
        (f"{name}, near its boundary", near_boundary(study.crane, fb)) for name, fb in list(loops)
    ]
    return loops
