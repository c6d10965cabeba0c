"""Benchmark and agreement of the scale experiment's lanes (``cranedrake.lanes.experiment``)
against the experiment diagram they copy, on the calibrated model (Fig 6.6's 30 s run).

Prints, from one run on this machine:

* wall times: the Drake diagram; the platform's deck record (once per batch); one lane
  interpreted (the kernel in plain Python, the same functions); one lane compiled; batches of
  100 and 1000 compiled lanes on all cores; with ratios against the compiled lane (the
  fastest honest way to do the same run);
* agreement: the interpreted lane against the diagram over the whole run (bit for bit), the
  compiled lane against the diagram (until numba's arccos, the C library's, and numpy's part
  in the last bit, then the loop's sensitivity takes over);
* that sensitivity: the 30 s peak for starts 1e-15 to 1e-10 rad apart, and over sixteen noise
  seeds.

Usage: python analysis/benchmark_experiment_lanes.py [--horizon 30]
"""

import argparse
import time

import numpy as np

from cranedrake import params
from cranedrake.builders import build_scale_experiment
from cranedrake.calibration.experiment import CALIBRATED
from cranedrake.lanes import experiment as be
from cranedrake.lanes import experiment_inputs as bi


def _lane(theta0=0.0, seed=0):
    u = CALIBRATED
    return bi.ExperimentLane(
        u.crane(), u.sensors(noise_seed=seed), u.servo(), params.SCALE_CONTROL, theta0=theta0
    )


def _timed(f):
    start = time.perf_counter()
    out = f()
    return out, time.perf_counter() - start


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--horizon", type=float, default=30.0)
    args = parser.parse_args(argv)
    horizon, motion, lane = args.horizon, params.scale_model_resonant_motion(), _lane()
    run, t_diagram = _timed(
        lambda: build_scale_experiment(
            lane.crane, motion, lane.feedback, lane.sensors, lane.servo
        ).simulate(horizon)
    )
    _, t_deck = _timed(
        lambda: bi.deck_record(motion, horizon, lane.crane, (0.005, 0.05, bi.LOG_PERIOD))
    )
    be.run_experiment_lanes([lane], motion, 1.0)  # compile (or load numba's cache)
    slow, t_slow = _timed(
        lambda: be.run_experiment_lanes([lane], motion, horizon, history_every=1, compiled=False)
    )
    fast, t_fast = _timed(lambda: be.run_experiment_lanes([lane], motion, horizon, history_every=1))
    _, t_100 = _timed(lambda: be.run_experiment_lanes([lane] * 100, motion, horizon))
    _, t_1000 = _timed(lambda: be.run_experiment_lanes([lane] * 1000, motion, horizon))
    print(
        f"Fig 6.6's calibrated run, {horizon:g} s (the deck record, {t_deck:.1f} s, is "
        "shared by a batch and kept)"
    )
    rows = [
        ("Drake diagram", t_diagram, 1),
        ("lane, interpreted", t_slow, 1),
        ("lane, compiled", t_fast, 1),
        ("100 lanes, compiled", t_100, 100),
        ("1000 lanes, compiled", t_1000, 1000),
    ]
    for name, wall, n in rows:
        print(
            f"  {name:22s} {wall:8.3f} s   {wall / n:8.4f} s a run   "
            f"{wall / n / (t_1000 / 1000):8.1f}x the compiled batch's run"
        )
    d_slow = np.max(np.abs(slow.theta[0] - run.theta))
    diff = np.abs(fast.theta[0] - run.theta)
    apart = fast.t[np.argmax(diff > 1e-12)] if np.any(diff > 1e-12) else None
    print(f"interpreted lane vs diagram: max |d theta| {d_slow:.3g} rad over the run")
    print(
        f"compiled lane vs diagram: max |d theta| {diff.max():.3g} rad; first above 1e-12 "
        f"rad at t = {apart} s"
    )
    starts = be.run_experiment_lanes(
        [_lane(theta0=t) for t in (0.0, 1e-15, 1e-14, 1e-13, 1e-12, 1e-11, 1e-10)], motion, horizon
    )
    seeds = be.run_experiment_lanes([_lane(seed=s) for s in range(16)], motion, horizon)
    for name, batch in (("starts 1e-15..1e-10 rad apart", starts), ("16 noise seeds", seeds)):
        p, b = batch.stats[:, 0], batch.stats[:, 2]
        print(
            f"{name}: peak {p.min():.3f}-{p.max():.3f} ({p.mean():.3f} +- {p.std():.3f}) "
            f"rad, boom peak-to-peak {b.min():.3f}-{b.max():.3f} rad"
        )


if __name__ == "__main__":
    main()
