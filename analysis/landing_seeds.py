"""Landings of one scenario over many seeds of its sea, for each landing mode: the touchdown
speed's mean, spread and largest, the share of touchdowns in each phase, and the snap load
factor (issue 28; until the batch engine has landing lanes, one Drake diagram a landing, about
40 s each for 400 s of landing).

    python analysis/landing_seeds.py scenarios/tacs_landing_ss3.yaml --seeds 12 \\
        [--modes naive,routine,routine_ahc] [--jobs 2] [--out results/landing_seeds.json]

Progress on the terminal, one line a landing; the result is written once, atomically, at the
end (an interrupt leaves no file).
"""

from __future__ import annotations

import argparse
import json
import multiprocessing
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import replace
from pathlib import Path

import numpy as np


def one(path: str, seed: int, mode: str) -> dict:
    from cranedrake.builders.landing import simulate_landing
    from cranedrake.files.scenario import load_scenario

    scenario = load_scenario(path)
    s = scenario.landing
    rec = simulate_landing(
        replace(s.sea, seed=seed), s.crane_table, s.lighter_table, scenario.horizon, s.scene,
        s.container, s.hoist, replace(s.routine, mode=mode),
    )  # fmt: skip
    return {"seed": seed, "mode": mode, **rec.metrics}


def summarise(rows: list) -> dict:
    out = {}
    for mode in sorted({r["mode"] for r in rows}):
        mine = [r for r in rows if r["mode"] == mode]
        v = np.array([r["impact_speed_m_s"] for r in mine], float)
        phases = [r["touchdown_phase"] for r in mine]
        out[mode] = {
            "landings": len(mine),
            "impact_speed_mean_m_s": float(np.nanmean(v)),
            "impact_speed_sd_m_s": float(np.nanstd(v, ddof=1)) if len(v) > 1 else None,
            "impact_speed_max_m_s": float(np.nanmax(v)),
            "touchdown_phase_share": {p: phases.count(p) / len(phases) for p in set(phases)},
            "snap_load_factor_max": float(max(r["snap_load_factor"] for r in mine)),
            "landed_share": sum(bool(r["landed"]) for r in mine) / len(mine),
        }
    return out


def main(argv=None) -> int:
    from cranedrake.files.outputs import write_text

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenario")
    parser.add_argument("--seeds", type=int, default=12)
    parser.add_argument("--modes", default="naive,routine,routine_ahc")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--out", default="results/landing_seeds.json")
    args = parser.parse_args(argv)
    modes = [m.strip() for m in args.modes.split(",") if m.strip()]
    work = [(args.scenario, seed, mode) for seed in range(args.seeds) for mode in modes]
    start = time.perf_counter()
    rows = []
    ctx = multiprocessing.get_context("forkserver")
    with ProcessPoolExecutor(max_workers=args.jobs, mp_context=ctx) as pool:
        futures = [pool.submit(one, *w) for w in work]
        for n, f in enumerate(as_completed(futures), 1):
            r = f.result()
            rows.append(r)
            print(
                f"[{time.perf_counter() - start:6.0f} s] {n}/{len(work)} seed {r['seed']} "
                f"{r['mode']}: touchdown {r['impact_speed_m_s']:.3f} m/s "
                f"({r['touchdown_phase']})",
                flush=True,
            )
    result = {"scenario": args.scenario, "seeds": args.seeds, "summary": summarise(rows),
              "landings": sorted(rows, key=lambda r: (r["mode"], r["seed"]))}  # fmt: skip
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    write_text(out, json.dumps(result, indent=1, default=float) + "\n")
    print(json.dumps(result["summary"], indent=1))
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
