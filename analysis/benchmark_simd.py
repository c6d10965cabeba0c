"""Lanes over SIMD: does a structure-of-arrays step across lanes beat the per-lane loop?
(issue 22; not a test: wall times vary with the machine, tests never assert them.)

The batch engine steps each lane in its own loop (``lanes.planar._lane``, lanes spread over the
cores by ``prange``). The alternative the issue names is a structure-of-arrays step: the state
of a block of lanes as (variables, lanes) arrays, each stage one loop over the lanes, so that
the compiler vectorises across lanes. This script measures both on the planar lane's own
functions (no copy: the loops call the kernel's own ``lanes.planar._terms``, the law's
``_reference`` and ``lanes.planar._derivatives``: one whole derivative per lane):

1. **Where the per-lane step's time goes**: the same lane with the thesis's three sinusoids
   and with an 80-component sea; the difference is the ship-motion sums (``lanes.planar._ship``).
2. **What is vectorised already**: a census of the compiled planar kernel's machine code
   (numba's ``inspect_asm``): packed AVX arithmetic on ymm registers (4 doubles) against
   scalar arithmetic, and the calls to libm's scalar ``sin``/``cos``/``acos``.
3. **The derivative over a block of lanes**, the work a SoA step would vectorise: one loop
   over N lanes calling ``_derivatives``, with the lanes' state laid out (lanes, variables)
   (AoS, as each lane's own loop holds it) and (variables, lanes) (SoA), compiled with
   ``fastmath``; ns per lane-derivative, best of ``--repeat``, and the census of each loop.

The per-lane loop wins when the derivative's loop over lanes does not vectorise: numba's
LLVM has no vector sin/cos/acos unless Intel's SVML is installed (``numba.config.USING_SVML``,
printed), and each call to the scalar libm function splits the loop body into scalar pieces.

Usage: python analysis/benchmark_simd.py [--lanes N] [--repeat K] [--json FILE]
"""

from __future__ import annotations

import argparse
import json
import math
import re
import time

import numba
import numpy as np

from cranedrake import params, seas
from cranedrake.files.outputs import write_text
from cranedrake.lanes import planar
from cranedrake.lanes.planar_inputs import Lane, prepare
from cranedrake.params.crane import PlanarNumbers
from cranedrake.physics.kinematics import feedback_tip_target

ROWS: dict = {}


def census(asm: str) -> dict:
    """Counts of packed-double AVX arithmetic (ymm), scalar-double arithmetic and libm calls."""
    lines = asm.splitlines()
    arith = r"v?(add|sub|mul|div|fmadd\w*|fmsub\w*|fnmadd\w*|fnmsub\w*|sqrt|max|min)"
    packed = sum(1 for s in lines if re.search(rf"\b{arith}pd\b.*%ymm", s))
    packed_x = sum(1 for s in lines if re.search(rf"\b{arith}pd\b.*%xmm", s))
    scalar = sum(1 for s in lines if re.search(rf"\b{arith}sd\b", s))
    calls = {
        f: sum(1 for s in lines if re.search(rf"\${f}(@PLT)?,", s))
        for f in ("sin", "cos", "acos", "asin", "atan2")
    }
    svml = sum(1 for s in lines if "__svml" in s)
    return {
        "packed_ymm": packed,
        "packed_xmm": packed_x,
        "scalar": scalar,
        "libm_calls": calls,
        "svml_calls": svml,
    }


def asm_of(dispatcher) -> str:
    """Every compiled signature's machine code, together."""
    return "\n".join(dispatcher.inspect_asm().values())


@numba.njit(fastmath=True)
def _block(x, delayed, ship, numbers, gains, law, out, repeat):
    """``_derivatives`` over the lanes, indexed [lane, variable]. Called on C-ordered arrays
    (AoS: each lane's variables together) and on the transposes of C-ordered (variable,
    lane) arrays (SoA: each variable contiguous over the lanes); numba compiles one loop per
    layout."""
    for _ in range(repeat):
        for j in range(x.shape[0]):
            q = numbers[j]
            p = PlanarNumbers(q[0], q[1], q[2], q[3], q[4], q[5], q[6], q[7], q[8])
            xj = (x[j, 0], x[j, 1], x[j, 2], x[j, 3], x[j, 4])
            roll, heave = (ship[j, 0], ship[j, 1], ship[j, 2]), (ship[j, 3], ship[j, 4], ship[j, 5])
            sway = (ship[j, 6], ship[j, 7], ship[j, 8])
            target = feedback_tip_target(
                (delayed[j, 0], delayed[j, 1], delayed[j, 2]), law[j, 0], law[j, 1]
            )
            xd, tdd, torque = planar._derivatives(
                xj,
                planar._reference(target, roll, p, True),
                planar._terms(xj, roll, heave, sway, p, True),
                roll,
                heave,
                sway,
                p,
                (gains[j, 0], gains[j, 1], gains[j, 2]),
                (law[j, 0], law[j, 1], 0.0, law[j, 2]),
                True,
            )
            for i in range(5):
                out[j, i] = xd[i]


@numba.njit(fastmath=True)
def _sines(x, out):
    for i in range(x.shape[0]):
        out[i] = math.sin(x[i])


def best_of(f, repeat: int) -> float:
    """The shortest of ``repeat`` timed calls of ``f`` [s]."""
    best = np.inf
    for _ in range(repeat):
        start = time.perf_counter()
        f()
        best = min(best, time.perf_counter() - start)
    return best


def sine_throughput(repeat: int) -> dict:
    """ns per sin of a double: numba's loop (libm, scalar) and numpy's ufunc (its own SIMD
    kernels where the CPU has them)."""
    x = np.random.default_rng(1).uniform(-3.0, 3.0, 1 << 20)
    out = np.empty_like(x)
    _sines(x, out)
    return {
        "numba_libm_ns": best_of(lambda: _sines(x, out), repeat) / x.shape[0] * 1e9,
        "numpy_ns": best_of(lambda: np.sin(x, out), repeat) / x.shape[0] * 1e9,
    }


def block_inputs(n: int, seed: int = 0):
    """The thesis's controlled crane's numbers on ``n`` lanes, states spread around its start."""
    crane, law = params.tacs1(), params.TACS_CONTROL
    arrays = prepare([Lane(crane, params.tacs1_resonant_motion(crane), law)], 0)
    rng = np.random.default_rng(seed)
    x = arrays["x_init"][:, :5].repeat(n, axis=0) + 0.01 * rng.standard_normal((n, 5))
    delayed = 0.01 * rng.standard_normal((n, 3))
    ship = 0.01 * rng.standard_normal((n, 9))
    numbers = arrays["numbers"].repeat(n, axis=0)
    gains = arrays["pid"].repeat(n, axis=0)
    lw = arrays["law"].repeat(n, axis=0)
    return x, delayed, ship, numbers, gains, lw


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--lanes", type=int, default=1024, help="lanes in the block")
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--json", default=None)
    args = parser.parse_args()
    print(f"numba {numba.__version__}, SVML in use: {numba.config.USING_SVML}")
    import llvmlite.binding as ll

    ROWS["svml"] = bool(numba.config.USING_SVML)
    ROWS["llvm_has_svml"] = bool(ll.targets.has_svml())
    print(f"  LLVM built with SVML support: {ROWS['llvm_has_svml']}")
    ROWS["sin"] = sine_throughput(args.repeat)
    print(
        "0. one sin of a double: numba's loop (libm) {numba_libm_ns:.1f} ns, numpy's ufunc "
        "{numpy_ns:.1f} ns".format(**ROWS["sin"])
    )

    # 1. the ship-motion sums' share of one planar lane
    crane, law = params.tacs1(), params.TACS_CONTROL
    sea = seas.SeaState(hs=1.88, tp=8.8, heading=np.pi / 2, components=80, seed=0)
    motion = seas.ship_motion.crane_motion(sea, seas.rao.tacs1_proxy(), params.TACS_CRANE2_POSITION)
    few = Lane(crane, params.tacs1_resonant_motion(crane), law)
    many = Lane(crane, motion, law)
    planar.run_batch([few], 1.0)
    for key, lane in (("lane_thesis_s", few), ("lane_80_components_s", many)):
        ROWS[key] = best_of(lambda lane=lane: planar.run_batch([lane], 600.0), args.repeat)
    steps = 60_000
    share = 1.0 - ROWS["lane_thesis_s"] / ROWS["lane_80_components_s"]
    print(
        f"1. one planar lane, 600 s: thesis sinusoids {ROWS['lane_thesis_s']:.4f} s "
        f"({ROWS['lane_thesis_s'] / steps * 1e9:.0f} ns a step), 80 components "
        f"{ROWS['lane_80_components_s']:.4f} s: the motion sums are {100 * share:.0f} % of it"
    )

    # 2. what the compiled kernel vectorises already
    # The cached kernel cannot be inspected: the same loop compiled afresh, on one core, and
    # run once through run_batch in its place.
    fresh = numba.njit(fastmath=True)(planar._all_lanes)
    cached, planar._compiled = planar._compiled, fresh
    try:
        planar.run_batch([many], 0.1)
    finally:
        planar._compiled = cached
    kernel_census = census(asm_of(fresh))
    ROWS["kernel_census"] = kernel_census
    print(f"2. the planar kernel's machine code: {kernel_census}")

    # 3. the derivative over a block of lanes, AoS and SoA
    aos = block_inputs(args.lanes)
    soa = tuple(np.ascontiguousarray(a.T).T for a in aos)  # (variable, lane) in memory
    inner = max(1, 200_000 // args.lanes)
    out_aos = np.empty((args.lanes, 5))
    out_soa = np.empty((5, args.lanes)).T
    times = {}
    for key, arrays, out in (("aos", aos, out_aos), ("soa", soa, out_soa)):
        _block(*arrays, out, 1)  # compile this layout's loop
        times[key] = best_of(lambda a=arrays, o=out: _block(*a, o, inner), args.repeat)
    t_aos, t_soa = times["aos"], times["soa"]
    # fastmath lets the compiler contract the two loops differently: equal to rounding.
    if not np.allclose(out_aos, out_soa, rtol=1e-12, atol=1e-12):
        raise AssertionError("the AoS and SoA loops differ: the experiment is not like for like")
    per = args.lanes * inner
    ROWS["derivative_aos_ns"] = t_aos / per * 1e9
    ROWS["derivative_soa_ns"] = t_soa / per * 1e9
    # One machine-code listing per layout, in the order compiled: AoS (C), then SoA (F).
    listings = list(_block.inspect_asm().values())
    ROWS["census_aos"], ROWS["census_soa"] = census(listings[0]), census(listings[1])
    print(
        f"3. _derivatives over {args.lanes} lanes: AoS {ROWS['derivative_aos_ns']:.1f} ns, "
        f"SoA {ROWS['derivative_soa_ns']:.1f} ns a lane-derivative "
        f"(SoA/AoS {t_soa / t_aos:.2f}; outputs equal to 1e-12)"
    )
    print(f"   AoS loop: {ROWS['census_aos']}")
    print(f"   SoA loop: {ROWS['census_soa']}")
    if args.json:
        write_text(args.json, json.dumps(ROWS, indent=2))


if __name__ == "__main__":
    main()
