"""
A stability chart for your own cable (eq 5.6, Figs 5.2 and 5.3)
===============================================================

The linearized loop theta'' + 2 mu theta' + w0^2 theta + k (theta''(t - tau) + 2 mu
theta'(t - tau)) = 0 for a 15 m cable: the damping of its rightmost root over (k, tau / T),
the unstable region shaded, and the best delay for the thesis's gain k = 0.05.
"""

import matplotlib.pyplot as plt
import numpy as np

from cranedrake import stability
from cranedrake.units import THESIS_GRAVITY

length, mu = 15.0, 0.001  # [m], [1/s]
omega0 = stability.omega0_from_length(length, THESIS_GRAVITY)
period = 2 * np.pi / omega0
k = np.linspace(0.0, 0.6, 25)
tau_over_T = np.linspace(0.02, 1.5, 40)
dmap = stability.damping_map(k, tau_over_T * period, omega0, mu)
best = stability.best_delay(0.05, omega0, mu)
print(
    f"T = {period:.2f} s; at k = 0.05 the best delay is {best[0]:.2f} s "
    f"(tau / T = {best[0] / period:.3f}), damping {best[1]:.4f} 1/s"
)

# %%
fig, ax = plt.subplots(figsize=(7, 4.5), constrained_layout=True)
stable = np.where(dmap.damping > 0, dmap.damping, np.nan)
c = ax.contourf(tau_over_T, k, stable, levels=12, cmap="Blues")
ax.contourf(
    tau_over_T,
    k,
    (dmap.damping < 0).astype(float),
    levels=[0.5, 1.5],
    colors=["#d62728"],
    alpha=0.35,
)
fig.colorbar(c, ax=ax, label="damping -Re(s) [1/s]")
ax.plot(best[0] / period, 0.05, "k*", markersize=12, label="best tau at k = 0.05")
ax.set_xlabel("tau / T")
ax.set_ylabel("gain k")
ax.set_title(f"l = {length:g} m: unstable in red")
ax.legend(loc="upper right")
plt.show()
