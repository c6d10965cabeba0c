"""Landings of one scenario over many seeds of its sea, for each landing mode, in the landing
lanes (``cranedrake.lanes.landing``; ``landing.study.run_transfers``): the shares of safe
landings, lift-offs and transfers, the touchdown speed's mean, 95th percentile and largest,
the re-hit probability and the snap load factor (issue 28).

    python analysis/landing_seeds.py scenarios/tacs_landing_ss3.yaml --seeds 32 \\
        [--modes naive,routine,routine_ahc] [--out results/landing_seeds.json]

Progress on the terminal after each chunk of lanes; the result is written once, atomically,
at the end (an interrupt leaves no file).
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path


def main(argv=None) -> int:
    from cranedrake.files.outputs import write_text
    from cranedrake.files.scenario import load_scenario
    from cranedrake.landing import study

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenario")
    parser.add_argument("--seeds", type=int, default=32)
    parser.add_argument("--modes", default="naive,routine,routine_ahc")
    parser.add_argument("--out", default="results/landing_seeds.json")
    args = parser.parse_args(argv)
    modes = tuple(m.strip() for m in args.modes.split(",") if m.strip())
    setup = load_scenario(args.scenario).landing
    if setup is None:
        raise SystemExit(f"{args.scenario}: no landing section")
    start = time.perf_counter()

    def progress(done, total):
        print(f"[{time.perf_counter() - start:6.0f} s] {done}/{total} landings", flush=True)

    rows = study.run_transfers(setup, [setup.sea], args.seeds, modes, progress=progress)
    summary = {mode: v for (_, mode), v in study.summarise(rows, 1, modes).items()}
    result = {"scenario": args.scenario, "seeds": args.seeds, "summary": summary,
              "landings": rows}  # fmt: skip
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    write_text(out, json.dumps(result, indent=1, default=float) + "\n")
    print(json.dumps(summary, indent=1))
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
