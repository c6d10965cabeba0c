"""The two cranes of the stability charts (section 5.3), the scale model of Figs 5.2 and 5.3
(l = 3.33 ft, g = 32.2 ft/s^2, mu = 0.01 1/s) and the T-ACS (l = 89 ft, mu = 0), and the
chart drawing that Figs 5.2, 5.3 and ``cranedrake stability`` share."""

from __future__ import annotations

import numpy as np
from matplotlib.ticker import MaxNLocator

from cranedrake import params, stability
from cranedrake.figures._common import plt

CASES = {
    "scale": ("scale model: l = 3.33 ft, mu = 0.01 1/s", params.scale_model().cargo),
    "tacs": ("T-ACS: l = 89 ft, mu = 0", params.tacs1().cargo),
}


def damping_grid(
    omega0: float, mu: float, tau_over_T_max: float, k_max: float, grid: int, progress=None
):
    """(k, tau / T, DampingMap) on a grid of k in [0, k_max] and tau / T in (0, max];
    ``progress(done, total)`` after each delay (``stability.damping_map``)."""
    period = 2 * np.pi / omega0
    k = np.linspace(0.0, k_max, grid)
    tau_T = np.linspace(tau_over_T_max / grid, tau_over_T_max, grid)
    return k, tau_T, stability.damping_map(k, tau_T * period, omega0, mu, progress=progress)


def stability_charts(tau_over_T_max: float, k_max: float, grid: int):
    """One chart per crane of ``CASES``, side by side, with each one's damping grid.

    Returns (figure, [(axes, name, cargo, k, tau / T, DampingMap)], arrays for the NPZ)."""
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5), sharey=True)
    cases, arrays = [], {}
    for ax, (name, (label, cargo)) in zip(axes, CASES.items()):
        k, tau_T, dmap = damping_grid(
            cargo.natural_frequency, cargo.damping, tau_over_T_max, k_max, grid
        )
        ax.set_xlabel("tau / T")
        ax.set_title(label)
        arrays[f"{name}.k"], arrays[f"{name}.tau_over_T"] = k, tau_T
        arrays[f"{name}.damping"], arrays[f"{name}.damping_ratio"] = (
            dmap.damping,
            dmap.damping_ratio,
        )
        cases.append((ax, name, cargo, k, tau_T, dmap))
    axes[0].set_ylabel("gain k")
    return fig, cases, arrays


#: One colour meaning across the stability figures (Figs 5.2, 5.3, ``cranedrake stability``):
#: light red is unstable; the damping of the stable loops is a blue scale (grey means nothing).
UNSTABLE_COLOUR = "#e8a0a0"
DAMPING_CMAP = "Blues"


def shade_unstable(ax, k, tau_T, dmap, color=UNSTABLE_COLOUR) -> None:
    """Fill where the rightmost root has a positive real part (``UNSTABLE_COLOUR``)."""
    ax.contourf(tau_T, k, (dmap.damping < 0).astype(float), levels=[0.5, 1.5], colors=[color])


def draw_damping(fig, ax, k, tau_T, dmap, levels: int = 12) -> None:
    """Filled contours of -Re(s) where stable (``DAMPING_CMAP``, darker: more damped), with a
    colour bar whose
    levels are round numbers (matplotlib's ``MaxNLocator``: 0.1, 0.2, ... not 0.0775, ...)."""
    damping = dmap.damping
    stable = np.where(damping > 0, damping, np.nan)
    bounds = MaxNLocator(nbins=levels, steps=[1, 2, 2.5, 5, 10]).tick_values(0.0, np.nanmax(stable))
    cs = ax.contourf(tau_T, k, stable, levels=bounds[bounds >= 0], cmap=DAMPING_CMAP)
    fig.colorbar(cs, ax=ax, label="damping -Re(s) [1/s]")
