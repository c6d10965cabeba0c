"""A run's response plot (``RunRecord.plot``), the visualizer apart from the models: stacked
panels on one time axis, in the style of python-control's response plots, each one quantity
with its unit, angles in degrees: the swing (the uncontrolled twin dashed, the statistics'
window marked and its significant amplitude drawn), the boom (and its command where the run
logs it), the ship's motion at the crane (roll, and the heave and sway) and, for the 3-D crane,
the out-of-plane swing, the slew and the cable length. ``cranedrake simulate`` draws it for
every scenario.
"""

from __future__ import annotations

import math

import numpy as np

from cranedrake.figures._common import plt
from cranedrake.metrics import significant, window

#: One colour per quantity across the package's figures: the controlled run, the uncontrolled
#: twin, the statistics' window, the ship.
COLOURS = {"controlled": "C0", "uncontrolled": "0.45", "window": "#f2f2f2", "ship": "C2"}


def _deg(x):
    return np.degrees(np.asarray(x, dtype=float))


def _panel_swing(ax, run, reference, name, label, statistics_from):
    if reference is not None and name in reference:
        ax.plot(
            reference.t,
            _deg(reference[name]),
            "--",
            lw=0.8,
            color=COLOURS["uncontrolled"],
            label="uncontrolled",
        )
    ax.plot(run.t, _deg(run[name]), lw=0.9, color=COLOURS["controlled"], label=label)
    w = window(run.t, statistics_from)
    sig = math.degrees(significant(run[name][w]))
    for sign in (1, -1):
        ax.axhline(sign * sig, color=COLOURS["controlled"], ls=":", lw=0.8)
    text = f"significant, t >= {statistics_from:g} s: {label} {sig:.3g} deg"
    if reference is not None and name in reference:
        ref = math.degrees(significant(reference[name][window(reference.t, statistics_from)]))
        text += f", uncontrolled {ref:.3g} deg"
    ax.text(
        1.0,
        1.02,
        text,
        transform=ax.transAxes,
        ha="right",
        va="bottom",
        fontsize=8,
    )


def plot_run(run, reference=None, title: str = "", label: str = "controlled", statistics_from=0.0):
    """The response plot of a ``RunRecord`` (module docstring); ``reference`` the uncontrolled
    twin (dashed), ``statistics_from`` [s] the statistics' window (the time before it is
    shaded). Returns the figure."""
    three_d = "phi" in run
    panels = [("theta", "in-plane swing theta [deg]")]
    if three_d:
        panels.append(("phi", "out-of-plane swing phi_c [deg]"))
    panels.append(("boom", "boom angles [deg]" if three_d else "boom angle to the deck [deg]"))
    if three_d:
        panels.append(("l", "cable length l [m]"))
    ship_angles = [n for n in ("roll", "pitch") if n in run]
    ship_moves = [n for n in ("heave", "sway") if n in run]
    if ship_angles:
        panels.append(("ship_angles", f"ship's {' and '.join(ship_angles)} [deg]"))
    if ship_moves:
        panels.append(("ship_moves", f"{' and '.join(ship_moves)} at the crane [m]"))
    fig, axes = plt.subplots(
        len(panels), 1, figsize=(9, 1.9 * len(panels) + 1.0), sharex=True, squeeze=False
    )
    axes = axes[:, 0]
    for ax, (what, ylabel) in zip(axes, panels, strict=True):
        if statistics_from > 0:
            ax.axvspan(run.t[0], statistics_from, color=COLOURS["window"], zorder=0)
        if what in ("theta", "phi"):
            _panel_swing(ax, run, reference, what, label, statistics_from)
        elif what == "boom":
            ax.plot(run.t, _deg(run.beta), lw=0.9, label="luff beta")
            if three_d and "sigma" in run:  # in the files' convention, from the bow
                ax.plot(run.t, 90.0 - _deg(run.sigma), lw=0.9, label="slew (from the bow)")
            if "beta_ref" in run:
                ax.plot(run.t, _deg(run.beta_ref), "--", lw=0.8, label="luff command")
        elif what == "l":
            ax.plot(run.t, run.l, lw=0.9, color=COLOURS["controlled"])
        elif what == "ship_angles":
            for n, style in zip(ship_angles, ("-", "--"), strict=False):
                ax.plot(run.t, _deg(run[n]), style, lw=0.8, color=COLOURS["ship"], label=n)
        elif what == "ship_moves":
            for n, style in zip(ship_moves, ("-", "--"), strict=False):
                ax.plot(run.t, run[n], style, lw=0.8, color=COLOURS["ship"], label=n)
        ax.set_ylabel(ylabel, fontsize=9)
        ax.grid(alpha=0.3)
        handles, _ = ax.get_legend_handles_labels()
        if len(handles) > 1:
            # beside the panel, never over the data
            ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, frameon=False)
    axes[-1].set_xlabel("time [s]")
    if statistics_from > 0:
        axes[0].text(
            0.0,
            1.02,
            f"shaded: the start-up left out of the statistics (t < {statistics_from:g} s)",
            transform=axes[0].transAxes,
            fontsize=8,
            va="bottom",
        )
    fig.suptitle(title)
    fig.tight_layout()
    return fig


def sea_spectrum_panel(ax, sea, t) -> float:
    """Draw a sea's target spectrum and its realisation's components (a^2 / (2 dw), seeded as
    ``waves.realise`` draws them) on ``ax``; return the realisation's Hs, 4 sigma of its
    surface at the instants ``t`` (the check of a realised sea against its spectrum, shared by
    the sea page and the operability report)."""
    from cranedrake.seas.waves import realise

    waves = realise(sea)
    lo, hi = sea.frequency_band()
    w = np.linspace(lo, hi, 1000)
    ax.plot(w, sea.density(w), color="k", lw=1.0, label="target S(w)")
    ax.plot(
        waves.omega,
        waves.amplitude**2 / (2 * waves.bin_width),
        ".",
        ms=3,
        color=COLOURS["controlled"],
        label=f"the {waves.omega.size} realised components",
    )
    return 4 * float(np.std(waves.elevation(np.asarray(t, dtype=float))))


def plot_sea(sea, motion, crane, run, reference=None, statistics_from: float = 0.0):
    """The sea page of a scenario in a sea state (``simulate`` writes it as
    ``<name>_sea.png``; the reproduce report's sea-state-4 page for the user's own case): (a)
    the sea's spectrum, its target and its realised components, with the realisation's Hs (4
    sigma of the surface over the run) against the asked one; (b) the ship's motion at the
    crane as the run met it (``motion``, the realised components: sway, heave and roll times
    the tip's height, m^2 s), the pendulum's w0 dotted; (c) the cable angle's spectrum over
    the statistics' window (Welch), controlled and uncontrolled, in deg^2 s. Returns the
    figure."""
    from scipy.signal import welch

    from cranedrake.seas.rao import DOFS

    fig, axes = plt.subplots(3, 1, figsize=(9, 9))
    lo, hi = sea.frequency_band()
    t = np.asarray(run.t, dtype=float)
    hs = sea_spectrum_panel(axes[0], sea, t)
    axes[0].set_title(
        f"(a) the sea: Hs {sea.hs:g} m asked, {hs:.3g} m realised over the run (4 sigma); "
        f"Tp {sea.tp:g} s",
        fontsize=10,
    )
    axes[0].set_ylabel("S [m^2 s]")
    omega = np.abs(np.asarray(motion.omega, dtype=float))
    width = np.gradient(np.sort(omega)) if omega.size > 1 else np.ones(1)
    width = width[np.argsort(np.argsort(omega))]
    height = crane.boom.nominal_tip_height
    for name, scale in (("sway", 1.0), ("heave", 1.0), ("roll", height)):
        power = (scale * np.abs(motion.c[DOFS.index(name)])) ** 2 / (2 * width)
        label = "roll x tip height" if name == "roll" else name
        axes[1].plot(omega, power, ".", ms=3, label=label)
    axes[1].set_ylabel("at the crane [m^2 s]")
    axes[1].set_title("(b) the ship's motion at the crane, as the run met it", fontsize=10)
    w0 = crane.cargo.natural_frequency
    for ax in axes[:2]:
        ax.axvline(w0, color="k", ls=":", lw=0.8)
        ax.set_xlabel("frequency [rad/s] (dotted: the pendulum's w0)")
    for r, name, style in ((reference, "uncontrolled", "--"), (run, "controlled", "-")):
        if r is None:
            continue
        wr = window(r.t, statistics_from)
        fs = 1.0 / float(np.median(np.diff(r.t)))  # each record at its own rate
        # segments of 300 s (0.02 rad/s apart), or the whole window if shorter
        f, p = welch(np.degrees(r.theta[wr]), fs=fs, nperseg=min(int(np.sum(wr)), int(300 * fs)))
        colour = COLOURS["uncontrolled" if name == "uncontrolled" else "controlled"]
        axes[2].plot(2 * np.pi * f, p / (2 * np.pi), style, color=colour, lw=0.9, label=name)
    axes[2].axvline(w0, color="k", ls=":", lw=0.8)
    top = min(hi, max(4 * 2 * math.pi / sea.tp, 3 * w0))
    for ax in axes:
        ax.set_xlim(0, top)
    axes[2].set_xlabel("frequency [rad/s]")
    axes[2].set_ylabel("swing [deg^2 s]")
    axes[2].set_title(
        f"(c) the cable angle's spectrum, t >= {statistics_from:g} s (Welch)", fontsize=10
    )
    for ax in axes:
        ax.grid(alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, frameon=False)
    fig.tight_layout()
    return fig


def plot_landing(rec, reference=None, title: str = "", weight: float = 1.0):
    """One landing's plot (``builders.landing.LandingRecord``; ``reference``: the naive
    landing, dashed): the cargo's bottom above the deck with the routine's phases shaded,
    the rope's tension and the deck's push over the cargo's weight, and the winch's rate and
    command; returns the figure."""
    from cranedrake.landing.routine import PHASES

    fig, axes = plt.subplots(3, 1, figsize=(9, 7.6), sharex=True, layout="constrained")
    runs = [(rec, "-", COLOURS["controlled"], "this landing")]
    if reference is not None:
        runs.insert(0, (reference, "--", COLOURS["uncontrolled"], "naive"))
    for r, style, colour, label in runs:
        axes[0].plot(r.t, r.gap[0], style, lw=0.9, color=colour, label=label)
        axes[1].plot(r.t, r.loads[0] / weight, style, lw=0.9, color=colour, label=f"rope, {label}")
        axes[1].plot(r.t, r.loads[1] / weight, style, lw=0.6, color="C3", label=f"deck, {label}")
        axes[2].plot(r.t, r.state[5], style, lw=0.9, color=colour, label=f"winch, {label}")
    axes[2].plot(rec.t, rec.command, ":", lw=0.8, color="k", label="command")
    phase = rec.phase.astype(int)
    edges = np.flatnonzero(np.diff(phase)) + 1
    bounds = np.r_[0, edges, phase.size - 1]
    for n, (a, b) in enumerate(zip(bounds[:-1], bounds[1:], strict=True)):
        p = phase[a]
        if p % 2:
            axes[0].axvspan(rec.t[a], rec.t[b], color=COLOURS["window"], zorder=0)
        axes[0].text(rec.t[a], 1.0 + 0.06 * (n % 4), PHASES[p], fontsize=8, va="bottom",
                     transform=axes[0].get_xaxis_transform())  # fmt: skip
    axes[0].axhline(0.0, color="k", lw=0.6)
    axes[0].set_ylabel("cargo above deck [m]")
    axes[1].set_ylabel("load / weight")
    axes[2].set_ylabel("pay-out rate [m/s]")
    axes[2].set_xlabel("t [s]")
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(loc="center left", bbox_to_anchor=(1.01, 0.5), fontsize=8)
    m = rec.metrics
    fig.suptitle(
        f"{title}: touchdown {m.get('impact_speed_m_s', float('nan')):.2f} m/s at "
        f"{m.get('touchdown_time_s', float('nan')):.0f} s, snap load factor "
        f"{m.get('snap_load_factor', float('nan')):.2f} (DAF "
        f"{m.get('dynamic_amplification_factor', float('nan')):.2f})",
        fontsize=10,
    )
    return fig
