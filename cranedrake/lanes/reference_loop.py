"""The controlled crane without Drake: one lane of the batch engine (``cranedrake.lanes.planar``),
stepped as the Drake diagram steps (Drake's RK3 at fixed steps of the delay's sample period,
the delay line's sample-and-hold, the PID's integrator, the diagram's start), by default
interpreted: a plain Python loop.

It is the check of the diagram's wiring that shares none of it (the tests compare the two
runs) and the plain-loop baseline of the benchmarks. It used to be a separate RK4 loop; the
batch engine now holds the one copy of that stepping.
"""

from __future__ import annotations

from cranedrake.lanes.planar import run_batch
from cranedrake.lanes.planar_inputs import Lane
from cranedrake.params import Crane, DelayedFeedback


def controlled_crane(
    crane: Crane,
    motion,
    law: DelayedFeedback,
    horizon: float,
    theta0: float = 0.0,
    compiled: bool = False,
):
    """The controlled crane for ``horizon`` seconds; returns (t, theta, beta) at the sample
    times (``batch.run_batch`` of one lane; ``compiled=False``: interpreted)."""
    result = run_batch(
        [Lane(crane, motion, law, theta0)], horizon, history_every=1, compiled=compiled
    )
    return result.t, result.theta[0], result.beta[0]
