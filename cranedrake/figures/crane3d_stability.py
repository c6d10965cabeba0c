"""The 3-D crane's stability rows of ``cranedrake reproduce`` (``figures.crane3d`` runs the rest):
the decoupling of the planes, the slew loop against eq 5.6, the slew-gain chart and the held
crane's modes (``stability.crane3d``).
"""

from __future__ import annotations

import numpy as np

from cranedrake import params, stability
from cranedrake.figures._common import (
    Row,
    plt,
    save_figure,
)
from cranedrake.params import DelayedFeedback, SwingFeedback
from cranedrake.stability import crane3d as crane3d_stability
from cranedrake.units import deg

#: The slew chart's grid (gains, delays as fractions of the period) and its sample period.
#: The 3-D cases' controller: the thesis's T-ACS gains at 20 samples/s.
LAW_3D = DelayedFeedback(gain=0.05, delay=2.5, sample_period=0.05)


def preset(planar, mu):
    """A slewing crane from a planar preset with the cargo damping ``mu`` and a boom with
    inertia about its own axis (1 % of I_c), for the cross-check."""
    c = planar()
    c3 = params.slewing(
        params.Crane(c.boom, params.Cargo(c.cargo.cable_length, mu, c.cargo.mass), c.pid),
        params.crane3d.TACS_HOUSE_INERTIA,
        boom_axial_inertia=0.01 * c.boom.inertia,
    )
    return c3


CHART_GAINS = (-0.5, -0.2, 0.05, 0.2, 0.5)


CHART_DELAYS_OVER_T = (0.1, 0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 2.0)


CHART_SAMPLE_PERIOD = 0.1


def stability_rows(out, result) -> list[Row]:
    """The 3-D loop's linearization: the held boom's modes, plane coupling, the slew chart (the
    preset's servo) and its cross-check against eq 5.6 with stiff servos and fine sampling
    (where the two must meet: the characteristic function is eq 5.6's with (k_s, tau_s + h/2),
    h/2 the sampled line's mean lag; the servo's compliance is what remains, ~ 1 / pole^2)."""
    slewed = params.tacs1_3d(slew_angle=deg(45.0))
    w0, period = slewed.cargo.natural_frequency, slewed.cargo.period
    linear = crane3d_stability.linearize_open_loop_3d(slewed, SwingFeedback(LAW_3D, LAW_3D))
    coupling = crane3d_stability.plane_coupling(linear, w0 * np.array([0.3, 1.0, 3.0]))
    delays = np.array(CHART_DELAYS_OVER_T) * period
    h = CHART_SAMPLE_PERIOD
    luff = DelayedFeedback(0.05, round(2.5 / h) * h, h)
    chart = crane3d_stability.slew_chart(slewed, CHART_GAINS, np.round(delays / h) * h, luff, h)
    agree = float(np.mean(chart.stable("drake") == chart.stable("eq56")) * 100)
    fine = 0.01
    errors = {}
    for pole in (40.0, 100.0):  # the servos' poles over w0: the tip nearer the law's
        stiff = params.slewing(
            params.tacs1(pole_over_omega0=pole),
            params.crane3d.TACS_HOUSE_INERTIA,
            deg(45.0),
            pole_over_omega0=pole,
        )
        check = crane3d_stability.slew_chart(
            stiff, (-0.3, 0.3), (1.0, 2.5), DelayedFeedback(0.05, 2.5, fine), fine
        )
        eq_lag = np.array(
            [
                [stability.rightmost_root(k, tau + fine / 2, w0, 0.0) for tau in check.delays]
                for k in check.gains
            ]
        )
        errors[pole] = float(np.max(np.abs(check.drake - eq_lag)))
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for label, roots, marker in (
        ("Drake, sampled 3-D loop", chart.drake, "o"),
        ("eq 5.6 with (k_s, tau_s)", chart.eq56, "x"),
    ):
        kk, tt = np.meshgrid(chart.gains, chart.delays / period, indexing="ij")
        ax.scatter(
            tt[roots.real < 0],
            kk[roots.real < 0],
            marker=marker,
            color="C2",
            label=f"{label}: stable",
        )
        ax.scatter(
            tt[roots.real >= 0],
            kk[roots.real >= 0],
            marker=marker,
            color="C3",
            label=f"{label}: unstable",
        )
    ax.set_xlabel("tau_s / T")
    ax.set_ylabel("slew gain k_s")
    ax.set_title("Out-of-plane (slew) loop stability, T-ACS boom slewed 45 deg")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    save_figure(
        fig,
        out,
        "crane3d_slew_chart",
        result,
        arrays={
            "gains": chart.gains,
            "delays": chart.delays,
            "drake_roots": chart.drake,
            "eq56_roots": chart.eq56,
        },
    )
    held_in, held_out = crane3d_stability.held_crane_modes(slewed)
    return [
        Row(
            "held_boom_inplane_growth_per_s",
            held_in.real,
            "1/s",
            note="uncontrolled, boom held "
            "by its servos, linearized: the luff PID's integral feeds the in-plane swing",
        ),
        Row(
            "held_boom_outplane_growth_per_s",
            held_out.real,
            "1/s",
            note="the slew PD's compliance damps the out-of-plane swing",
        ),
        Row(
            "linear_plane_coupling",
            coupling,
            "",
            note="largest |cross| / |direct| transfer of "
            "the opened 3-D loop, boom slewed 45 deg: the planes decouple",
        ),
        Row(
            "slew_chart_agreement_pct",
            agree,
            "%",
            note="stable/unstable, Drake's 3-D loop "
            f"(preset slew servo, h = {h:g} s) vs eq 5.6, {chart.drake.size} points",
        ),
        Row(
            "slew_chart_max_root_diff_per_s",
            float(np.max(np.abs(chart.drake - chart.eq56))),
            "1/s",
            note="the preset servo's tracking and the sampling move the roots",
        ),
        Row(
            "slew_crosscheck_max_root_err_per_s",
            errors[100.0],
            "1/s",
            note="servos with poles at 100 w0, h = 0.01 s, vs eq 5.6 at tau + h/2",
        ),
        Row(
            "slew_crosscheck_root_err_40w0_per_s",
            errors[40.0],
            "1/s",
            note="at 40 w0: the PD's compliance, ~ 1 / pole^2, is what is left",
        ),
    ]
