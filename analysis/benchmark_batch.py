"""Benchmark of the batch engine (cranedrake.lanes.planar) against the Drake diagram and a plain
Python loop of the same work, in the same run (not a test: wall times vary with the machine).

Fig 6.5's controlled T-ACS run, 600 s at h = 0.01 s, one lane:
  * the Drake diagram of Python LeafSystems under Drake's RK3 at fixed steps of h (the batch
    engine's exact twin);
  * the plain Python loop (cranedrake.lanes.reference_loop: the kernel interpreted, one lane);
  * the batch kernel compiled by numba (after a first call that compiles or loads the cache).
Then throughput: N lanes of 600 s in an irregular sea (sea state 4 on the T-ACS proxy, 80
components), the compiled kernel over both cores.

The same lanes then run as a study (cranedrake.lanes.study: chunks written to a folder) in-process
and on a Dask LocalCluster of two one-thread workers, to show what chunking and Dask cost.

Usage: python analysis/benchmark_batch.py [--lanes N] [--components M] [--no-study]
"""

import argparse
import tempfile
import time

import numpy as np

from cranedrake import params, seas
from cranedrake.builders import BoomDrive, build_crane_diagram
from cranedrake.builders.crane3d import build_crane3d_diagram
from cranedrake.builders.parts import simulator_config
from cranedrake.lanes import study
from cranedrake.lanes.crane3d import run_batch3d
from cranedrake.lanes.crane3d_inputs import Lane3d
from cranedrake.lanes.planar import run_batch
from cranedrake.lanes.planar_inputs import Lane
from cranedrake.lanes.reference_loop import controlled_crane
from cranedrake.seas.ship_motion import motion_at_point, planar_crane_motion, realise


def timed(label, f, repeat=1):
    best = np.inf
    for _ in range(repeat):
        start = time.perf_counter()
        out = f()
        best = min(best, time.perf_counter() - start)
    print(f"  {label:46s} {best:9.4f} s")
    return best, out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--lanes", type=int, default=1000)
    parser.add_argument("--components", type=int, default=80)
    parser.add_argument("--no-study", action="store_true", help="skip the study timings")
    args = parser.parse_args()
    crane, law = params.tacs1(), params.TACS_CONTROL
    motion = params.tacs1_resonant_motion(crane)
    horizon = 600.0
    lane = Lane(crane, motion, law)
    print("One 600 s controlled T-ACS lane (Fig 6.5), h = 0.01 s:")
    run_batch([lane], 1.0)  # compile, or load the cached kernel
    t_diagram, _ = timed(
        "Drake diagram (Python LeafSystems, RK3)",
        lambda: build_crane_diagram(crane, motion, law, BoomDrive.PID).simulate(
            horizon, config=simulator_config("runge_kutta3", law.sample_period, None)
        ),
    )
    t_loop, _ = timed(
        "plain Python loop (reference_loop: the kernel interpreted)",
        lambda: controlled_crane(crane, motion, law, horizon),
    )
    t_comp, _ = timed("batch kernel, numba", lambda: run_batch([lane], horizon), repeat=5)
    print(
        f"  ratios to the compiled lane: diagram {t_diagram / t_comp:.0f}x, plain loop "
        f"{t_loop / t_comp:.0f}x"
    )

    sea = seas.SeaState(hs=1.88, tp=8.8, heading=np.pi / 2, components=args.components)
    table = seas.rao.tacs1_proxy()
    motions = [
        seas.ship_motion.crane_motion(
            seas.SeaState(
                hs=sea.hs, tp=sea.tp, heading=sea.heading, components=sea.components, seed=s
            ),
            table,
            params.TACS_CRANE2_POSITION,
        )
        for s in range(16)
    ]
    lanes = [Lane(crane, motions[i % len(motions)], law) for i in range(args.lanes)]
    run_batch(lanes[:2], 1.0)
    t_many, result = timed(
        f"{args.lanes} irregular lanes x 600 s, numba, 2 cores", lambda: run_batch(lanes, horizon)
    )
    t_one, _ = timed(
        "one irregular lane x 600 s, numba", lambda: run_batch(lanes[:1], horizon), repeat=3
    )
    print(
        f"  {args.lanes / t_many:.0f} lanes/s; 10,000 lanes would take "
        f"{10_000 / args.lanes * t_many / 60:.1f} min; "
        f"unreachable lanes: {int(result.unreachable.sum())}"
    )
    three_d(args)
    if args.no_study:
        return
    source = study.LaneList(lanes)
    for label, scheduler in (("in-process", None), ("LocalCluster, 2 workers", "local")):
        with tempfile.TemporaryDirectory() as folder:
            t_study, run = timed(
                f"study, {label}, chunks of 250",
                lambda folder=folder, scheduler=scheduler: study.run_study(
                    source, folder, horizon, chunk_size=250, scheduler=scheduler
                ),
            )
        same = np.array_equal(run.result.statistics(), result.statistics(), equal_nan=True)
        print(f"    {t_study / t_many:.2f}x the single batch; bit-identical to it: {same}")


def three_d(args):
    """The crane in three dimensions: one 600 s lane with both laws (Fig 6.5's sea, slewed
    0.4 rad), the 3-D diagram against the compiled lane, and N/10 irregular lanes."""
    crane = params.tacs1_3d(slew_angle=0.4)
    law = params.SwingFeedback(params.TACS_CONTROL, params.TACS_CONTROL)
    motion = params.tacs1_resonant_motion(crane.crane)
    lane = Lane3d(crane, motion, law)
    print("One 600 s controlled 3-D T-ACS lane (slew and luff laws), h = 0.01 s:")
    run_batch3d([lane], 1.0)
    t_diagram, _ = timed(
        "Drake 3-D diagram (RK3 at fixed steps)",
        lambda: build_crane3d_diagram(crane, motion, law).simulate(
            600.0, config=simulator_config("runge_kutta3", 0.01, None)
        ),
    )
    t_comp, _ = timed("3-D batch kernel, numba", lambda: run_batch3d([lane], 600.0), repeat=3)
    print(f"  ratio: diagram {t_diagram / t_comp:.0f}x the compiled lane")
    n = max(2, args.lanes // 10)
    table = seas.rao.tacs1_proxy()
    motions = [
        planar_crane_motion(
            motion_at_point(
                realise(
                    seas.SeaState(
                        hs=1.88, tp=8.8, heading=np.radians(120), components=args.components, seed=s
                    )
                ),
                table,
                (params.TACS_CRANE2_POSITION[0], 0.0, 0.0),
            )
        )
        for s in range(8)
    ]
    lanes = [Lane3d(crane, motions[i % 8], law) for i in range(n)]
    t_many, _ = timed(
        f"{n} irregular 3-D lanes x 600 s, numba, 2 cores", lambda: run_batch3d(lanes, 600.0)
    )
    print(f"  {n / t_many:.1f} lanes/s")


if __name__ == "__main__":
    main()
