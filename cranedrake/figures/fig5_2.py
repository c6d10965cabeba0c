"""Fig 5.2: the linear stability chart, gain k against delay tau / T, unstable regions shaded.

Shading from the sign of the rightmost characteristic root on a grid (``stability.damping_map``:
every root, including the neutral chain's), the transition curves of eqs 5.10-5.11 drawn over
it (``stability.stability_boundaries``). For the scale model (the thesis's parameters) and the
T-ACS. The headline number: the smallest tau / T at which the scale model's loop with
k = 0.05 loses stability (the thesis: near T/2 as k -> 0).
"""

from __future__ import annotations

import numpy as np

from cranedrake import stability
from cranedrake.figures._common import FigureResult, Row, output_dir, save_figure, script_main
from cranedrake.figures._stability_cases import shade_unstable, stability_charts

TAU_OVER_T_MAX = 2.0
K_MAX = 0.95


def run(out="results", grid: int = 160) -> FigureResult:
    out = output_dir(out)
    result = FigureResult("fig5_2", "linear stability chart (k, tau / T)", None)
    fig, cases, arrays = stability_charts(TAU_OVER_T_MAX, K_MAX, grid)
    for ax, name, cargo, k, tau_T, dmap in cases:
        w0, mu, T = cargo.natural_frequency, cargo.damping, cargo.period
        shade_unstable(ax, k, tau_T, dmap)
        for br in stability.stability_boundaries(w0, mu, TAU_OVER_T_MAX * T, k_max=K_MAX):
            keep = br.k >= 0
            ax.plot(br.tau[keep] / T, br.k[keep], "k", lw=0.8)
        ax.set_xlim(0, TAU_OVER_T_MAX)
        ax.set_ylim(0, K_MAX)
        first = stability.first_instability_delay(0.05, w0, mu, TAU_OVER_T_MAX * T) / T
        key = "first_boundary_tau_over_T" if name == "scale" else "first_boundary_tau_over_T_tacs"
        result.rows.append(Row(key, first, "tau/T", note=f"{name}, k = 0.05; thesis: near 1/2"))
    closed = np.sqrt(1 - 0.05) / 2
    result.rows.append(
        Row(
            "first_boundary_closed_form_mu0",
            closed,
            "tau/T",
            note="pi sqrt(1 - k) / w0 for mu = 0, k = 0.05",
        )
    )
    fig.suptitle("Fig 5.2: linear stability (red: unstable)")
    save_figure(fig, out, "fig5_2", result, arrays)
    return result


main = script_main(run, __doc__)
