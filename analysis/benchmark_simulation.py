"""Benchmark: the 600 s controlled T-ACS run (Fig 6.5) through the Drake diagram, against a
plain Python loop computing the same equations, in the same process.

    python analysis/benchmark_simulation.py [--horizon 600] [--repeats 3]

The plain loop (``cranedrake.lanes.reference_loop``, the batch engine's kernel interpreted) steps
the
boom-cargo state, the PID integrator and the delay line as the diagram does: Drake's RK3 at
steps of h (the delay's sample period), a ring buffer for the delay line. It calls the same
scalar functions as the LeafSystems; what
differs is the framework: Drake's diagram, ports, caching and error-controlled RK3 against a
bare loop. Prints both wall times, their ratio and
the largest difference between the two cable-angle histories. Not a test: no timing is
asserted anywhere.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from cranedrake import params
from cranedrake.builders import BoomDrive, build_crane_diagram
from cranedrake.lanes.reference_loop import controlled_crane


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument("--horizon", type=float, default=600.0, help="simulated seconds")
    parser.add_argument("--repeats", type=int, default=3, help="best of this many runs")
    args = parser.parse_args(argv)
    crane = params.tacs1()
    motion = params.tacs1_resonant_motion(crane)
    law = params.TACS_CONTROL

    def best(fn):
        times, out = [], None
        for _ in range(args.repeats):
            start = time.perf_counter()
            out = fn()
            times.append(time.perf_counter() - start)
        return min(times), out

    handles = build_crane_diagram(crane, motion, law, BoomDrive.PID)
    t_drake, run = best(lambda: handles.simulate(args.horizon))
    t_plain, (t_p, theta_p, _) = best(lambda: controlled_crane(crane, motion, law, args.horizon))
    theta_d = np.interp(t_p, run.t, run.theta)
    diff = np.max(np.abs(theta_d - theta_p))
    print(f"controlled T-ACS, {args.horizon:g} s simulated, best of {args.repeats}")
    print(f"  Drake diagram (RK3, accuracy 1e-7): {t_drake:8.3f} s wall, {run.steps} steps")
    print(f"  plain Python loop (reference_loop):  {t_plain:8.3f} s wall, {len(t_p) - 1} steps")
    print(f"  ratio Drake / plain:                {t_drake / t_plain:8.2f}")
    print(
        f"  largest |theta_drake - theta_plain|: {diff:.3g} rad "
        f"(peak theta {np.max(np.abs(theta_p)):.3g} rad)"
    )


if __name__ == "__main__":
    main()
