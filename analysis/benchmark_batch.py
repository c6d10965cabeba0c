"""Benchmark of the batch engine (cranedrake.lanes) against the Drake diagrams of the same work,
in the same run (not a test: wall times vary with the machine; tests never assert them).

Rows (600 s of simulated time each, h = 0.01 s), with their ``--json`` keys:

* ``lane_3d_s``: one 3-D lane, both laws, Fig 6.5's sea with the boom slewed 0.4 rad;
* ``lane_planar_s``: one planar lane, Fig 6.5's thesis sinusoids;
* ``lane_planar_irregular_s``: one planar lane in sea state 4 on the T-ACS proxy, 80 components;
* ``lanes_10k_s``: 10,000 irregular planar lanes on both cores (or ``--lanes N``, scaled to
  10,000 and reported with its count in ``lanes_count``);
* ``lanes_3d_per_s``: irregular 3-D lanes per second on both cores;
* ``diagram_planar_s``, ``diagram_planar_irregular_s`` (sea state 4, 200 components) and
  ``diagram_3d_s``: the Drake diagrams under Drake's RK3 at fixed steps, the lanes' twins (the
  planar one of compiled systems, ``systems.compiled``; the 3-D one's plant, law and strike
  monitor on numba, ``lanes.leaf_kernels``);
* ``diagram_planar_python_s``: the planar diagram of the Python LeafSystems (the reference);
* ``loop_planar_s``: the plain Python loop of the planar lane (``lanes.reference_loop``);
* ``reference_s``: a fixed numpy workload (LU solves and FFTs), measured in the same run, so that
  ratios to it compare machines.

Each row is the best and the median of ``--repeat`` runs (the diagrams once unless asked: they
take a minute), after a first call that compiles or loads the numba cache.

Profile of one planar lane (``analysis/benchmark_simd.py``): 500 ns a step at 600 s, of which
  the ship-motion sums (vectorised over the components, packed AVX) are 25 % with 80
  components; the rest is four derivatives of about ten libm sin/cos/acos calls each (13 ns a
  call) and the strike check. The law's tip target is computed once a step, the update
  shares k1's Lagrange terms and takes the last stage's reference (0.034 -> 0.028 s; the 3-D
  lane, its references carried the same way, 0.137 -> 0.116 s). A structure-of-arrays loop
  over lanes does not vectorise (no SVML in pip's llvmlite) and times the same as the
  per-lane loop.

Profile (one 3-D lane, perf and numba's own timing; the issue 22 measurements):

  per call, compiled (``--profile`` measures them again; 200,000 calls each):
    ship frame (frames3d.ship_frame)           69 ns   built 2x a step (was 9x)
    plant terms (crane3d_terms: M, b)          212 ns   3x a step (was 4x)
    4x4 solve (solve_spd, unrolled)             18 ns   (the list version: about 4.8 us)
    boom references (boom_reference_3d,
      Newton, 4 iterations)                    285 ns   4x a step: now the largest part
    strike geometry                            120 ns   1x a step
  A 600 s lane at h = 0.01 s (60,000 steps) went 0.62 -> 0.20 s here (3.3 us a step); what
  is left is mostly the references' Newton iterations and the plant's frames (trig).

Profile of the Drake diagrams (issue 22; perf and cProfile, this machine, loaded):

  planar, 120 s at h = 0.01 s, the simulator alone (no strike monitor):
    Python LeafSystems 3.05 s, compiled systems 1.46 s (2.1x); with the monitor 3.39 / 1.88 s
  where the compiled run's time goes (perf, 600 s):
    Drake's symbolic interpreter (Expression::Evaluate: tree walks, an Environment hash
      per call, std::pow for every factor of a product, 10 % alone)         ~45 %
    Drake's cache invalidation (DependencyTracker::NotePrerequisiteChange)  ~13 %
    the seven loggers (VectorLogSink, every step)                           ~13 %
    the strike monitor (Python, every step)                     ~20 us a step
  3-D, 20 s (cProfile): before, the law's references 280 us a call (4 a step) and the plant's
    derivatives ~190 us (3 a step), the ship's frame built 11 times a step; with the numba
    path (lanes.leaf_kernels) each is ~2 us of dispatch plus its port reads, and Drake's
    port evaluations from Python (Eval, ~90,000 calls) are now the largest part.
  The 3-D plant as compiled systems (staged: ship frame 20 us, boom and cable frames 54,
    boom points 13, (M, b) 78, Cholesky 8, solution 17) costs ~190 us a derivative, no
    better than the Python function: Drake's interpreter is ~100x slower per operation than
    numba, so the 3-D diagram uses numba on doubles instead.

Usage: python analysis/benchmark_batch.py [--json FILE] [--lanes N] [--repeat K]
       [--diagram-repeat K] [--no-diagrams] [--no-study]
"""

import argparse
import json
import os
import statistics
import tempfile
import time

import numpy as np

from cranedrake import params, seas
from cranedrake.builders import BoomDrive, build_crane_diagram
from cranedrake.builders.crane3d import build_crane3d_diagram
from cranedrake.builders.parts import simulator_config
from cranedrake.files.outputs import write_text
from cranedrake.lanes import study
from cranedrake.lanes.crane3d import run_batch3d
from cranedrake.lanes.crane3d_inputs import Lane3d
from cranedrake.lanes.planar import run_batch
from cranedrake.lanes.planar_inputs import Lane
from cranedrake.lanes.reference_loop import controlled_crane
from cranedrake.seas.ship_motion import motion_at_point, planar_crane_motion, realise

HORIZON = 600.0
ROWS: dict = {}


def timed(key, label, f, repeat=1):
    """Run ``f`` ``repeat`` times; record best and median under ``key``; return the output."""
    times, out = [], None
    for _ in range(repeat):
        start = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - start)
    best, median = min(times), statistics.median(times)
    ROWS[key] = {"best": best, "median": median, "repeats": repeat}
    print(f"  {label:58s} {best:9.4f} s (median {median:.4f} s, {repeat} runs)")
    return out


def reference_work():
    """A fixed numpy workload: 20 LU solves of 300 x 300 and 20 FFTs of 2^18 points."""
    rng = np.random.default_rng(0)
    a, b = rng.standard_normal((300, 300)), rng.standard_normal(300)
    x = rng.standard_normal(1 << 18)
    for _ in range(20):
        np.linalg.solve(a, b)
        np.fft.rfft(x)


def sea_state_motions(count, components, heading=np.pi / 2):
    table = seas.rao.tacs1_proxy()
    return [
        seas.ship_motion.crane_motion(
            seas.SeaState(hs=1.88, tp=8.8, heading=heading, components=components, seed=s),
            table,
            params.TACS_CRANE2_POSITION,
        )
        for s in range(count)
    ]


def planar(args):
    crane, law = params.tacs1(), params.TACS_CONTROL
    motion = params.tacs1_resonant_motion(crane)
    lane = Lane(crane, motion, law)
    print("Planar crane, Fig 6.5's controlled run, 600 s at h = 0.01 s:")
    run_batch([lane], 1.0)  # compile, or load the cached kernel
    timed("lane_planar_s", "one lane, compiled", lambda: run_batch([lane], HORIZON), args.repeat)
    if args.diagrams:
        for key, label, compiled in (
            ("diagram_planar_s", "Drake diagram (compiled systems, RK3 at fixed steps)", True),
            ("diagram_planar_python_s", "Drake diagram of the Python LeafSystems", False),
        ):
            timed(
                key,
                label,
                lambda compiled=compiled: build_crane_diagram(
                    crane, motion, law, BoomDrive.PID, compiled=compiled
                ).simulate(
                    HORIZON, config=simulator_config("runge_kutta3", law.sample_period, None)
                ),
                args.diagram_repeat,
            )
        timed(
            "loop_planar_s",
            "plain Python loop (reference_loop: the kernel interpreted)",
            lambda: controlled_crane(crane, motion, law, HORIZON),
            1,
        )
    motions = sea_state_motions(16, args.components)
    lanes = [Lane(crane, motions[i % 16], law) for i in range(args.lanes)]
    run_batch(lanes[:2], 1.0)
    timed(
        "lane_planar_irregular_s",
        f"one lane, sea state 4, {args.components} components",
        lambda: run_batch(lanes[:1], HORIZON),
        args.repeat,
    )
    result = timed(
        "lanes_10k_s",
        f"{args.lanes} irregular lanes, both cores",
        lambda: run_batch(lanes, HORIZON),
        1,
    )
    ROWS["lanes_count"] = args.lanes
    for stat in ("best", "median"):
        ROWS["lanes_10k_s"][stat] *= 10_000 / args.lanes  # scaled to 10,000 lanes
    if args.diagrams:
        irregular = sea_state_motions(1, 200)[0]
        timed(
            "diagram_planar_irregular_s",
            "Drake diagram, sea state 4 with 200 components",
            lambda: build_crane_diagram(crane, irregular, law, BoomDrive.PID).simulate(
                HORIZON, config=simulator_config("runge_kutta3", law.sample_period, None)
            ),
            args.diagram_repeat,
        )
    return lanes, result


def three_d(args):
    crane = params.tacs1_3d(slew_angle=0.4)
    law = params.SwingFeedback(params.TACS_CONTROL, params.TACS_CONTROL)
    motion = params.tacs1_resonant_motion(crane.crane)
    lane = Lane3d(crane, motion, law)
    print("3-D crane, both laws, Fig 6.5's sea with the boom slewed 0.4 rad, 600 s:")
    run_batch3d([lane], 1.0)
    timed("lane_3d_s", "one 3-D lane, compiled", lambda: run_batch3d([lane], HORIZON), args.repeat)
    if args.diagrams:
        timed(
            "diagram_3d_s",
            "Drake 3-D diagram (RK3 at fixed steps)",
            lambda: build_crane3d_diagram(crane, motion, law).simulate(
                HORIZON, config=simulator_config("runge_kutta3", 0.01, None)
            ),
            args.diagram_repeat,
        )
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
    n = max(2, args.lanes // 10)
    lanes = [Lane3d(crane, motions[i % 8], law) for i in range(n)]
    timed(
        "lanes_3d_s", f"{n} irregular 3-D lanes, both cores", lambda: run_batch3d(lanes, HORIZON), 1
    )
    ROWS["lanes_3d_per_s"] = n / ROWS["lanes_3d_s"]["best"]


def profile():
    """The 3-D derivative's parts, compiled, per call (the docstring's table)."""
    import numba

    from cranedrake.lanes import crane3d as kernel3d
    from cranedrake.physics import kinematics3d as k3
    from cranedrake.systems.crane3d_plant import crane3d_terms, solve_spd

    p = params.tacs1_3d(slew_angle=0.4).numbers
    motion = (
        (0.01, 0.02, 0.03),
        (0.1, 0.01, 0.02),
        (0.2, 0.1, 0.05),
        (0.02, 0.01, 0.003),
        (0.01, 0.002, 0.001),
        (0.005, 0.001, 0.0),
    )
    hoist = (27.1, 0.0, 0.0)

    @numba.njit
    def frames(n, motion):
        s = 0.0
        for i in range(n):
            roll = (motion[3][0] + i * 1e-12, motion[3][1], motion[3][2])
            f = kernel3d._frame((motion[0], motion[1], motion[2], roll, motion[4], motion[5]))
            s += f.columns[0][0]
        return s

    @numba.njit
    def terms(n, motion, hoist, p):
        f, s = kernel3d._frame(motion), 0.0
        for i in range(n):
            m, b = crane3d_terms(
                (0.4 + i * 1e-12, 0.5, 0.01, 0.02), (0.0, 0.01, 0.02, 0.01), f, motion[5], hoist, p
            )
            s += m[0][0] + b[1]
        return s

    @numba.njit
    def solves(n, motion, hoist, p):
        f = kernel3d._frame(motion)
        m, b = crane3d_terms(
            (0.4, 0.5, 0.01, 0.02), (0.0, 0.01, 0.02, 0.01), f, motion[5], hoist, p
        )
        s = 0.0
        for i in range(n):
            s += solve_spd(m, (b[0] + i * 1e-12, b[1], b[2], b[3]))[0]
        return s

    @numba.njit
    def references(n, motion, p):
        f, s = kernel3d._frame(motion), 0.0
        slew, luff = (0.4, 0.0, 0.0), (0.5, 0.0, 0.0)
        for i in range(n):
            targets = k3.swing_targets(
                (0.01 + i * 1e-12, 0.0, 0.0), (0.02, 0.0, 0.0), luff, 1.355, 1.355, p.L
            )
            a, b, _ = k3.boom_reference_3d(
                f,
                k3.swing_centre(f, p.d, p.phi),
                slew,
                targets,
                (slew, luff),
                (True, True),
                p.d,
                p.phi,
                p.L,
                4,
            )
            s += a[0] + b[0]
        return s

    out = {}
    for name, fn, extra in (
        ("ship_frame_ns", frames, (motion,)),
        ("crane3d_terms_ns", terms, (motion, hoist, p)),
        ("solve_spd_ns", solves, (motion, hoist, p)),
        ("boom_reference_3d_ns", references, (motion, p)),
    ):
        fn(10, *extra)
        n = 200_000
        start = time.perf_counter()
        fn(n, *extra)
        out[name] = (time.perf_counter() - start) / n * 1e9
        print(f"  {name:28s} {out[name]:8.0f} ns")
    ROWS["profile_3d"] = out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", default=None, help="write every row to this JSON file")
    parser.add_argument(
        "--lanes",
        type=int,
        default=1000,
        help="irregular lanes of the throughput row (scaled to 10,000)",
    )
    parser.add_argument("--components", type=int, default=80)
    parser.add_argument("--repeat", type=int, default=5, help="runs of each lane row")
    parser.add_argument("--diagram-repeat", type=int, default=1, help="runs of each diagram")
    parser.add_argument("--no-diagrams", dest="diagrams", action="store_false")
    parser.add_argument("--no-study", action="store_true", help="skip the study rows")
    parser.add_argument("--profile", action="store_true", help="the 3-D derivative's parts")
    args = parser.parse_args()
    print(f"numba threads: {os.environ.get('NUMBA_NUM_THREADS', 'default')}")
    timed("reference_s", "reference work (numpy LU solves and FFTs)", reference_work, 5)
    lanes, result = planar(args)
    three_d(args)
    if args.profile:
        profile()
    if not args.no_study:
        source = study.LaneList(lanes)
        for label, scheduler in (("in-process", None), ("LocalCluster, 2 workers", "local")):
            with tempfile.TemporaryDirectory() as folder:
                key = "study_in_process_s" if scheduler is None else "study_local_cluster_s"
                run = timed(
                    key,
                    f"the {args.lanes} lanes as a study, {label}, chunks of 250",
                    lambda folder=folder, scheduler=scheduler: study.run_study(
                        source, folder, HORIZON, chunk_size=250, scheduler=scheduler
                    ),
                )
            same = np.array_equal(run.result.statistics(), result.statistics(), equal_nan=True)
            print(f"    bit-identical to the single batch: {same}")
    ref = ROWS["reference_s"]["best"]
    print("In units of the reference work (best):")
    for key, row in ROWS.items():
        if isinstance(row, dict) and "best" in row and key != "reference_s":
            row["over_reference"] = row["best"] / ref
            print(f"  {key:28s} {row['over_reference']:10.2f}")
    if args.json:
        write_text(args.json, json.dumps(ROWS, indent=2) + "\n")
        print(f"wrote {args.json}")


if __name__ == "__main__":
    main()
