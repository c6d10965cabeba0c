"""RAO plots: amplitude and phase of each degree of freedom against the wave period, a line
per heading (``rao_figure``), for ``cranedrake rao`` and the operability report."""

from __future__ import annotations

import numpy as np

from cranedrake.seas.rao import DOFS, RaoTable

UNITS = ("m/m", "m/m", "m/m", "deg/m", "deg/m", "deg/m")


def rao_figure(table: RaoTable, headings_deg=None, period_range=(3.0, 30.0)):
    """A figure of 6 rows (surge ... yaw) x 2 columns (amplitude, phase [deg]) against the
    period 2 pi / omega [s], one line per heading (the table's, or ``headings_deg`` picked
    from them), MSS headings (0 following, 90 toward starboard, 180 head)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    heads = np.degrees(table.heading)
    if headings_deg is not None:
        keep = [int(np.argmin(np.abs(np.mod(heads - h + 180, 360) - 180))) for h in headings_deg]
    else:
        keep = list(range(table.heading.size))
        if len(keep) > 8:  # at most eight lines: every other heading
            keep = keep[:: int(np.ceil(len(keep) / 8))]
    period = 2 * np.pi / table.omega
    shown = (period >= period_range[0]) & (period <= period_range[1])
    fig, axes = plt.subplots(6, 2, figsize=(10, 13), sharex=True)
    for d, name in enumerate(DOFS):
        scale = np.degrees(1.0) if d >= 3 else 1.0
        for j in keep:
            z = table.rao[d, shown, j]
            label = f"{heads[j]:.0f} deg"
            axes[d, 0].plot(period[shown], np.abs(z) * scale, label=label)
            phase = np.degrees(np.angle(z))
            phase[np.abs(z) < 1e-4 * np.abs(table.rao[d]).max()] = np.nan  # no motion
            axes[d, 1].plot(period[shown], phase, ".", ms=2, label=label)
        axes[d, 0].set_ylabel(f"{name} [{UNITS[d]}]")
        axes[d, 1].set_ylabel(f"{name} phase [deg]")
        axes[d, 1].set_ylim(-180, 180)
        axes[d, 1].set_yticks([-180, -90, 0, 90, 180])
        for ax in axes[d]:
            ax.grid(True, alpha=0.3)
    axes[0, 0].legend(fontsize=7, title="heading (MSS)", title_fontsize=7)
    axes[-1, 0].set_xlabel("wave period [s]")
    axes[-1, 1].set_xlabel("wave period [s]")
    fig.suptitle(
        f"RAOs of {table.name} at the centre of gravity (MSS axes: x fwd, y stbd, z down; "
        "phase of Re{RAO a e^{+iwt}})",
        fontsize=9,
    )
    fig.tight_layout()
    return fig
