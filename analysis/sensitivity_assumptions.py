"""How the Fig 6.5 headline numbers depend on the values the thesis leaves open.

    python analysis/sensitivity_assumptions.py [--horizon 600] [--jobs 2]

Varies, one at a time about the preset: the boom pivot's height above the slew ring, the
nominal luff angle, the boom mass, and the boom PID's pole (as a multiple of w0). For each it
prints the controlled peak cable angle, the peak reduction against the fixed-boom crane
under the same forcing (roll 1 deg at f0, heave 1 ft at 2 f0, k = 0.05, tau = 2.5 s) and the
boom's peak-to-peak angle relative to the ship.
"""

from __future__ import annotations

import argparse
from concurrent.futures import ProcessPoolExecutor

import numpy as np

from cranedrake import params
from cranedrake.builders import BoomDrive, build_crane_diagram
from cranedrake.metrics import peak, reduction_pct
from cranedrake.units import deg, ft

VARIANTS = [
    ("preset", {}),
    ("pivot 6 ft above slew ring", {"pivot_above_slew_ring": ft(6.0)}),
    ("pivot 20 ft above slew ring", {"pivot_above_slew_ring": ft(20.0)}),
    ("luff angle 20 deg", {"luff_angle": deg(20.0)}),
    ("luff angle 45 deg", {"luff_angle": deg(45.0)}),
    ("boom mass 6 t", {"boom_mass": 6_000.0}),
    ("boom mass 24 t", {"boom_mass": 24_000.0}),
    ("PID pole 3 w0", {"pole_over_omega0": 3.0}),
    ("PID pole 10 w0", {"pole_over_omega0": 10.0}),
]


def evaluate(overrides: dict, horizon: float) -> tuple[float, float, float, float]:
    crane = params.tacs1(**overrides)
    motion = params.tacs1_resonant_motion(crane)
    unc = build_crane_diagram(crane, motion, None, BoomDrive.FIXED).simulate(horizon)
    ctl = build_crane_diagram(crane, motion, params.TACS_CONTROL, BoomDrive.PID).simulate(horizon)
    p_unc, p_ctl = peak(unc.theta), peak(ctl.theta)
    return p_unc, p_ctl, reduction_pct(p_unc, p_ctl), float(np.ptp(ctl.beta))


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument("--horizon", type=float, default=600.0)
    parser.add_argument("--jobs", type=int, default=2)
    args = parser.parse_args(argv)
    with ProcessPoolExecutor(args.jobs) as pool:
        futures = [pool.submit(evaluate, o, args.horizon) for _, o in VARIANTS]
        rows = [f.result() for f in futures]
    print(f"Fig 6.5 sensitivity, {args.horizon:g} s horizon (thesis: 98.8 %, boom 0.06 rad p-p)")
    print(
        f"{'variant':30s} {'unc. peak':>10s} {'ctl. peak':>10s} {'reduction':>10s} {'boom p-p':>9s}"
    )
    for (name, _), (p_unc, p_ctl, red, pp) in zip(VARIANTS, rows):
        print(f"{name:30s} {p_unc:8.4f} rad {p_ctl:8.5f} rad {red:8.2f} % {pp:7.4f} rad")


if __name__ == "__main__":
    main()
