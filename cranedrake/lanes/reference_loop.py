"""The controlled crane without Drake: one lane of the batch engine (``cranedrake.lanes.planar``),
stepped as the Drake diagram steps (Drake's RK3 at fixed steps of the delay's sample period,
the delay line's sample-and-hold, the PID's integrator, the diagram's start), by default
interpreted: a plain Python loop.

It calls the same physics functions as the diagram (eqs 5.3, 5.4, 5.14, the Lagrange plant)
and none of Drake's wiring: the tests compare the two runs, so it checks the diagram's wiring
(the ports, the delay line, the PID, the start), not its equations. It is also the plain-loop
baseline of the benchmarks. Its stepping is ``lanes.stepping``'s, the one copy every lane
kind uses.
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
    times (``lanes.planar.run_batch`` of one lane; ``compiled=False``: interpreted)."""
    result = run_batch(
        [Lane(crane, motion, law, theta0)], horizon, history_every=1, compiled=compiled
    )
    return result.t, result.theta[0], result.beta[0]
