"""Fig 5.3: the damping -Re(s) of the rightmost root over (k, tau / T); darker is more damped.

For the scale model (the thesis's parameters) and the T-ACS. The headline numbers, for the
scale model with k = 0.5: the delay that damps most (``stability.best_delay``; the thesis
advises choosing tau after k) and that damping.
"""

from __future__ import annotations

from cranedrake import stability
from cranedrake.figures._common import FigureResult, Row, output_dir, save_figure, script_main
from cranedrake.figures._stability_cases import (
    CASES,
    draw_damping,
    shade_unstable,
    stability_charts,
)

TAU_OVER_T_MAX = 1.0
K_MAX = 0.95


def run(out="results", grid: int = 200) -> FigureResult:
    fig, cases, arrays = stability_charts(TAU_OVER_T_MAX, K_MAX, grid)
    result = FigureResult("fig5_3", "damping of the rightmost root over (k, tau / T)", None)
    out = output_dir(out)
    for ax, _, _, k, tau_T, dmap in cases:
        draw_damping(fig, ax, k, tau_T, dmap)
        shade_unstable(ax, k, tau_T, dmap)  # the colour Fig 5.2 and the command use
        ax.contour(tau_T, k, dmap.damping, levels=[0.0], colors="r", linewidths=0.8)
    scale = CASES["scale"][1]
    w0, mu, T = scale.natural_frequency, scale.damping, scale.period
    tau_best, damp_best = stability.best_delay(0.5, w0, mu, tau_max=TAU_OVER_T_MAX * T)
    thesis_root = stability.rightmost_root(0.5, 0.55, w0, mu)
    tacs = CASES["tacs"][1]
    tacs_root = stability.rightmost_root(0.05, 2.5, tacs.natural_frequency, tacs.damping)
    result.rows = [
        Row("best_tau_over_T", tau_best / T, "tau/T", note="scale model, k = 0.5"),
        Row("best_tau_s", tau_best, "s", thesis=0.55, note="the thesis's choice for k = 0.5"),
        Row("max_damping_per_s", damp_best, "1/s", note="scale model, k = 0.5"),
        Row("damping_at_thesis_tau_per_s", -thesis_root.real, "1/s", note="k = 0.5, tau = 0.55 s"),
        Row(
            "damping_ratio_tacs",
            -tacs_root.real / abs(tacs_root),
            "",
            note="T-ACS, k = 0.05, tau = 2.5 s",
        ),
    ]
    fig.suptitle("Fig 5.3: damping of the delayed-feedback loop (shaded red: unstable)")
    save_figure(fig, out, "fig5_3", result, arrays)
    return result


main = script_main(run, __doc__)
