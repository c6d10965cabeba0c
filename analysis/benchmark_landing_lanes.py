"""Benchmark and agreement of the landing lanes (``cranedrake.lanes.landing``) against the
landing diagram they copy (``builders.landing.simulate_landing``), on the shipped landing
scenario (``scenarios/tacs_landing_ss3.yaml``: 150 wave components, the routine's lift-off
included).

Prints, from one run on this machine (each timing the best of ``--repeat``, with the spread):

* wall times for one landing of ``--horizon`` seconds: the Drake diagram at the lanes' fixed
  step; the Drake diagram error-controlled (its default); one lane interpreted (the kernel in
  plain Python, the same functions); one lane compiled; ``--lanes`` compiled lanes on all
  cores (per lane); with ratios against the compiled lane, the fastest honest way to do the
  same run;
* agreement: the compiled lane against the diagram at the same step (the state's largest
  difference over the run) and against the error-controlled diagram (the impact speed's).

Usage: python analysis/benchmark_landing_lanes.py [--horizon 120] [--lanes 32] [--repeat 3]
"""

import argparse
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

from cranedrake.builders.landing import simulate_landing
from cranedrake.files.scenario import load_scenario
from cranedrake.lanes.landing import STEP, LandingLane, run_landing_lanes

SCENARIO = Path(__file__).resolve().parents[1] / "scenarios" / "tacs_landing_ss3.yaml"


def _best(f, repeat):
    times, out = [], None
    for _ in range(repeat):
        start = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - start)
    return min(times), max(times), out


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--horizon", type=float, default=120.0)
    parser.add_argument("--lanes", type=int, default=32)
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args(argv)
    s = load_scenario(SCENARIO).landing
    routine = replace(s.routine, dwell_s=10.0)
    lane = LandingLane(s.sea, s.crane_table, s.lighter_table, s.scene, s.container, s.hoist,
                       routine)  # fmt: skip
    h = args.horizon
    run_landing_lanes([lane], 1.0)  # compile (or load the cached kernel) outside the timings

    def diagram(step):
        return simulate_landing(s.sea, s.crane_table, s.lighter_table, h, s.scene,
                                s.container, s.hoist, routine, step=step)  # fmt: skip

    rows = {}
    rows["diagram, fixed 2.5 ms"] = _best(lambda: diagram(STEP), 1)
    rows["diagram, error-controlled"] = _best(lambda: diagram(None), 1)
    rows["lane, interpreted"] = _best(
        lambda: run_landing_lanes([lane], h, keep=True, compiled=False), 1
    )
    rows["lane, compiled"] = _best(lambda: run_landing_lanes([lane], h, keep=True),
                                   args.repeat)  # fmt: skip
    many = [replace(lane, sea=replace(s.sea, seed=k)) for k in range(args.lanes)]
    lo, hi, _ = _best(lambda: run_landing_lanes(many, h), args.repeat)
    rows[f"{args.lanes} lanes compiled, per lane"] = (lo / args.lanes, hi / args.lanes, None)
    base = rows["lane, compiled"][0]
    print(f"one landing of {h:g} s, {s.sea.components} wave components (best of "
          f"{args.repeat} for the compiled runs; spread = slowest / best)")  # fmt: skip
    for name, (lo, hi, _) in rows.items():
        print(f"  {name:34s} {lo:9.4f} s  x{lo / base:8.1f}  spread {hi / lo:5.2f}")
    fixed = rows["diagram, fixed 2.5 ms"][2]
    free = rows["diagram, error-controlled"][2]
    _, (rec,) = rows["lane, compiled"][2]
    print(f"  lane vs fixed-step diagram: largest state difference "
          f"{np.max(np.abs(rec.state - fixed.state)):.2e}")  # fmt: skip
    a, b = rec.metrics["impact_speed_m_s"], free.metrics["impact_speed_m_s"]
    print(f"  lane vs error-controlled diagram: impact speed {a:.5f} against {b:.5f} m/s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
