"""The two cranes of the stability charts (section 5.3), the scale model of Figs 5.2 and 5.3
(l = 3.33 ft, g = 32.2 ft/s^2, mu = 0.01 1/s) and the T-ACS (l = 89 ft, mu = 0), and the
chart drawing that Figs 5.2, 5.3 and ``cranedrake stability`` share."""

from __future__ import annotations

import numpy as np

from .. import params, stability

CASES = {
    "scale": ("scale model: l = 3.33 ft, mu = 0.01 1/s", params.scale_model().cargo),
    "tacs": ("T-ACS: l = 89 ft, mu = 0", params.tacs1().cargo),
}


def damping_grid(omega0: float, mu: float, tau_over_T_max: float, k_max: float, grid: int):
    """(k, tau / T, DampingMap) on a grid of k in [0, k_max] and tau / T in (0, max]."""
    period = 2 * np.pi / omega0
    k = np.linspace(0.0, k_max, grid)
    tau_T = np.linspace(tau_over_T_max / grid, tau_over_T_max, grid)
    return k, tau_T, stability.damping_map(k, tau_T * period, omega0, mu)


def shade_unstable(ax, k, tau_T, dmap, color="0.75") -> None:
    """Fill where the rightmost root has a positive real part."""
    ax.contourf(tau_T, k, (dmap.damping < 0).astype(float), levels=[0.5, 1.5], colors=[color])


def draw_damping(fig, ax, k, tau_T, dmap, levels: int = 12) -> None:
    """Grey contours of -Re(s) where stable (darker: more damped), with a colour bar."""
    damping = dmap.damping
    cs = ax.contourf(tau_T, k, np.where(damping > 0, damping, np.nan),
                     levels=np.linspace(0, np.nanmax(damping), levels), cmap="Greys")
    fig.colorbar(cs, ax=ax, label="damping -Re(s) [1/s]")
