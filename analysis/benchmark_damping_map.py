"""Benchmark: the damping contour (Fig 5.3) on a 200 x 200 (k, tau) grid, on one core.

    OPENBLAS_NUM_THREADS=1 python analysis/benchmark_damping_map.py

Times ``stability.damping_map`` (continuation in tau), ``stability.damping_map_spectral``
(batched collocation eigenvalues at every point + batched Newton) and, for a
ratio, a plain per-point loop: numpy's eigenvalues of the same collocation matrix one grid
point at a time plus a scalar Newton polish, on a 20 x 20 sub-grid scaled up. Also reports the
largest difference between the two. Not a test: nothing here asserts a time.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

from cranedrake import params, stability


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument("--grid", type=int, default=200)
    args = parser.parse_args(argv)
    cargo = params.scale_model().cargo
    w0, mu, T = cargo.natural_frequency, cargo.damping, cargo.period
    k = np.linspace(0.0, 0.95, args.grid)
    tau = np.linspace(1.0 / args.grid, 1.0, args.grid) * T
    start = time.perf_counter()
    spectral = stability.damping_map_spectral(k, tau, w0, mu)
    t_spectral = time.perf_counter() - start
    start = time.perf_counter()
    dmap = stability.damping_map(k, tau, w0, mu)
    t_map = time.perf_counter() - start
    sub_k, sub_tau = k[:: args.grid // 20], tau[:: args.grid // 20]
    start = time.perf_counter()
    loop = np.array(
        [
            [
                stability.rightmost_root(a, b, w0, mu, nodes=stability.nodes_for(b, w0))
                for b in sub_tau
            ]
            for a in sub_k
        ]
    )
    t_loop = (time.perf_counter() - start) * (k.size * tau.size) / loop.size
    diff = np.max(np.abs(loop - dmap.root[:: args.grid // 20, :: args.grid // 20]))
    threads = os.environ.get("OPENBLAS_NUM_THREADS", "unset")
    print(f"damping map {args.grid} x {args.grid}, scale model (OPENBLAS_NUM_THREADS={threads})")
    print(f"  stability.damping_map (continuation): {t_map:7.3f} s")
    print(
        f"  stability.damping_map_spectral:       {t_spectral:7.3f} s "
        f"({t_spectral / t_map:.1f}x the continuation); largest difference "
        f"{np.max(np.abs(spectral.root - dmap.root)):.2e}"
    )
    print(f"  per-point loop (extrapolated):  {t_loop:7.2f} s")
    print(f"  ratio map / loop:               {t_map / t_loop:7.2f}")
    print(f"  largest root difference:        {diff:.2e}")


if __name__ == "__main__":
    main()
