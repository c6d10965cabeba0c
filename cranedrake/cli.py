"""The ``cranedrake`` command."""

from __future__ import annotations

import argparse
import sys
import time


def _reproduce(args) -> int:
    from .figures import FIGURES, reproduce

    only = [s for s in args.only.split(",") if s] if args.only else None
    start = time.perf_counter()
    print(f"cranedrake reproduce: {', '.join(only or FIGURES)} -> {args.out}/ "
          f"({args.jobs} process{'es' if args.jobs > 1 else ''})", flush=True)
    results = reproduce(args.out, only=only, jobs=args.jobs,
                        echo=lambda msg: print(msg, flush=True))
    for result in results.values():
        result.print()
    print(f"wrote {args.out}/summary.md and {args.out}/summary.json "
          f"in {time.perf_counter() - start:.1f} s")
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="cranedrake",
        description="Pendulation control of ship-mounted cranes (Drake systems framework).")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    rep = sub.add_parser("reproduce", help="reproduce the thesis's figures and numbers",
                         description="Run the thesis's figures; write PNG, CSV/NPZ, "
                                     "summary.md and summary.json to the output folder.")
    rep.add_argument("--out", default="results", help="output folder (default: results/)")
    rep.add_argument("--only", default="", help="comma-separated figure names, e.g. fig6_5")
    rep.add_argument("--jobs", type=int, default=2, help="worker processes (default: 2)")
    rep.set_defaults(func=_reproduce)
    return parser


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except (ValueError, TypeError, OSError) as exc:
        print(f"cranedrake: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
