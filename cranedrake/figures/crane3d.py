"""Beyond the thesis: the crane in three dimensions (slew and luff, spherical cargo, hoisting).

Two entries of ``reproduce`` (they run in parallel), both reporting under ``crane3d``:

* ``checks``: the 3-D plant against the planar ``BoomCargoPlant`` over Fig 6.5's run (slew
  fixed, no out-of-plane excitation, constant l; both diagrams on the same fixed RK2 steps of
  the delay's 0.01 s sample period), and against MultibodyPlant's inverse dynamics; the 3-D
  loop's linearization (``crane3d_stability``).
* ``cases``: a resonant sea exciting both planes (roll 1 deg and pitch 1 deg at the pendulum's
  frequency, a quarter period apart, heave 1 ft at twice it, the boom slewed 45 deg),
  uncontrolled, with the luff law only, and with both laws; an operator slew of 90 deg in 30 s
  on a still ship, with and without control; a hoist from 89 ft to 45 ft in 60 s during
  control in Fig 6.5's sea.

The 3-D cases run the controller at 20 samples/s (h = 0.05 s, tau = 2.5 s = 50 samples, the
thesis's T-ACS gains k = k_s = 0.05 on both planes), with the actuator limits of
``params.crane3d``'s presets.
"""

from __future__ import annotations

import math

import numpy as np

from cranedrake import params, stability
from cranedrake.builders import BoomDrive, build_crane_diagram
from cranedrake.builders.crane3d import OperatorCommands, build_crane3d_diagram
from cranedrake.builders.crane3d_multibody import inverse_dynamics_error
from cranedrake.builders.operator import Move
from cranedrake.builders.parts import simulator_config
from cranedrake.figures._common import (
    FigureResult,
    Row,
    output_dir,
    plt,
    save_figure,
    save_runs,
    script_main,
)
from cranedrake.figures.crane3d_stability import LAW_3D, preset, stability_rows
from cranedrake.files.report import crane3d_animation
from cranedrake.metrics import peak, reduction_pct
from cranedrake.params import ActuatorLimits, Harmonic, ShipMotion, SwingFeedback
from cranedrake.seas.ship_motion import calm
from cranedrake.units import deg, ft

RESONANT_HORIZON = 200.0  # s
SLEW_START, SLEW_DURATION, SLEW_AFTER = 10.0, 30.0, 100.0  # s
HOIST_START, HOIST_DURATION, HOIST_HORIZON = 60.0, 60.0, 240.0  # s
REDUCTION_HORIZON = 600.0  # s, Fig 6.5's run


def oblique_resonant_motion(crane) -> ShipMotion:
    """Roll 1 deg and pitch 1 deg at the pendulum's frequency (pitch a quarter period later),
    heave 1 ft at twice it."""
    f0 = crane.cargo.natural_frequency_hz
    return ShipMotion(
        roll=Harmonic(deg(1.0), f0),
        pitch=Harmonic(deg(1.0), f0, math.pi / 2),
        heave=Harmonic(ft(1.0), 2 * f0),
    )


def total_swing(run) -> np.ndarray:
    """The cable's angle from the vertical [rad]: acos(cos theta cos phi_c)."""
    return np.arccos(np.clip(np.cos(run.theta) * np.cos(run.phi), -1.0, 1.0))


def _rms(x) -> float:
    return float(np.sqrt(np.mean(np.square(x))))


def checks(out="results") -> FigureResult:
    out = output_dir(out)
    result = FigureResult("crane3d", "the crane in three dimensions", REDUCTION_HORIZON)
    crane3d = params.tacs1_3d(limits=ActuatorLimits())
    motion = params.tacs1_resonant_motion(crane3d.crane)
    # Both on the same fixed steps (RK2 at the delay's sample period): the comparison is of the
    # models, not of integrators.
    config = simulator_config("runge_kutta2", params.TACS_CONTROL.sample_period, None)
    run3 = build_crane3d_diagram(crane3d, motion, SwingFeedback(params.TACS_CONTROL)).simulate(
        REDUCTION_HORIZON, config=config
    )
    run2 = build_crane_diagram(crane3d.crane, motion, params.TACS_CONTROL, BoomDrive.PID).simulate(
        REDUCTION_HORIZON, config=config
    )
    mbp = max(
        inverse_dynamics_error(preset(c, mu), cases=8)
        for c in (params.tacs1, params.scale_model)
        for mu in (0.0, 0.3)
    )
    result.rows += stability_rows(out, result)
    result.rows += [
        Row(
            "planar_reduction_max_diff_rad",
            float(np.max(np.abs(run3.theta - run2.theta))),
            "rad",
            note="3-D plant, slew fixed, vs BoomCargoPlant over Fig 6.5's 600 s run",
        ),
        Row("planar_reduction_max_out_of_plane_rad", float(np.max(np.abs(run3.phi))), "rad"),
        Row(
            "mbp_max_rel_err",
            mbp,
            "",
            note="vs MultibodyPlant inverse dynamics, 6-DOF ship, "
            "hoisting, mu 0 and 0.3, T-ACS and scale model",
        ),
    ]
    return result


def cases(out="results", animate: bool = True) -> FigureResult:
    """The 3-D cases (module docstring); with ``animate`` also their Meshcat animations."""
    out = output_dir(out)
    result = FigureResult("crane3d", "the crane in three dimensions", RESONANT_HORIZON)
    slewed = params.tacs1_3d(slew_angle=deg(45.0))
    sea = oblique_resonant_motion(slewed.crane)
    resonant = {
        "uncontrolled": build_crane3d_diagram(slewed, sea).simulate(RESONANT_HORIZON),
        "luff_law": build_crane3d_diagram(slewed, sea, SwingFeedback(LAW_3D)).simulate(
            RESONANT_HORIZON
        ),
        "luff_and_slew_laws": build_crane3d_diagram(
            slewed, sea, SwingFeedback(LAW_3D, LAW_3D)
        ).simulate(RESONANT_HORIZON),
    }
    for name, run in resonant.items():
        result.rows += [
            Row(f"resonant_{name}_inplane_peak_rad", peak(run.theta), "rad"),
            Row(f"resonant_{name}_inplane_rms_rad", _rms(run.theta), "rad"),
            Row(f"resonant_{name}_outplane_peak_rad", peak(run.phi), "rad"),
            Row(f"resonant_{name}_outplane_rms_rad", _rms(run.phi), "rad"),
            Row(
                f"resonant_{name}_strike_time_s",
                run.strike_time,
                "s",
                note="none: no strike in the run",
            ),
            Row(
                f"resonant_{name}_slew_torque_saturated_s",
                run.events["slew_torque_saturated_s"],
                "s",
            ),
            Row(
                f"resonant_{name}_luff_torque_saturated_s",
                run.events["luff_torque_saturated_s"],
                "s",
            ),
        ]
    unc, both = resonant["uncontrolled"], resonant["luff_and_slew_laws"]
    result.rows += [
        Row(
            "inplane_reduction_pct",
            reduction_pct(peak(unc.theta), peak(both.theta)),
            "%",
            note="peak, luff and slew laws vs uncontrolled (up to the uncontrolled strike)",
        ),
        Row("outplane_reduction_pct", reduction_pct(peak(unc.phi), peak(both.phi)), "%"),
    ]

    crane = params.tacs1_3d()
    move = OperatorCommands(slew=(Move(SLEW_START, SLEW_DURATION, math.pi / 2),))
    horizon = SLEW_START + SLEW_DURATION + SLEW_AFTER
    slews = {
        name: build_crane3d_diagram(crane, calm(), fb, move).simulate(horizon)
        for name, fb in (("uncontrolled", None), ("controlled", SwingFeedback(LAW_3D, LAW_3D)))
    }
    after = {
        name: total_swing(run)[run.t >= SLEW_START + SLEW_DURATION] for name, run in slews.items()
    }
    last = {
        name: total_swing(run)[run.t >= horizon - 2 * crane.cargo.period]
        for name, run in slews.items()
    }
    result.rows += [
        Row(
            "slew_residual_swing_uncontrolled_rad",
            float(np.max(after["uncontrolled"])),
            "rad",
            note=f"largest swing in the {SLEW_AFTER:g} s after a 90 deg slew in 30 s",
        ),
        Row("slew_residual_swing_controlled_rad", float(np.max(after["controlled"])), "rad"),
        Row(
            "slew_final_swing_uncontrolled_rad",
            float(np.max(last["uncontrolled"])),
            "rad",
            note="over the last two periods",
        ),
        Row("slew_final_swing_controlled_rad", float(np.max(last["controlled"])), "rad"),
        Row(
            "slew_rate_saturated_s",
            slews["controlled"].events["slew_rate_saturated_s"],
            "s",
            note=f"at the slew limit {crane.limits.slew_rate:g} rad/s",
        ),
    ]

    hoist = OperatorCommands(hoist=(Move(HOIST_START, HOIST_DURATION, ft(45.0)),))
    hoisted = build_crane3d_diagram(
        crane, params.tacs1_resonant_motion(crane.crane), SwingFeedback(LAW_3D, LAW_3D), hoist
    ).simulate(HOIST_HORIZON)
    windows = {
        "before": hoisted.t < HOIST_START,
        "during": (hoisted.t >= HOIST_START) & (hoisted.t < HOIST_START + HOIST_DURATION),
        "after": hoisted.t >= HOIST_START + HOIST_DURATION,
    }
    result.rows += [
        Row(
            f"hoist_peak_swing_{w}_rad",
            float(np.max(total_swing(hoisted)[m])),
            "rad",
            note="89 ft to 45 ft in 60 s under control, the delays following the period"
            if w == "before"
            else "",
        )
        for w, m in windows.items()
    ]
    # What the delay's schedule buys at 45 ft: eq 5.6's rightmost root with tau kept at 2.5 s
    # and with tau scaled to the shorter period (both planes are the same loop).
    w45 = math.sqrt(crane.cargo.gravity / ft(45.0))
    scaled = LAW_3D.delay * math.sqrt(ft(45.0) / crane.cargo.cable_length)
    result.rows += [
        Row(
            "hoist_45ft_decay_fixed_delay_per_s",
            -stability.rightmost_root(LAW_3D.gain, LAW_3D.delay, w45, 0.0).real,
            "1/s",
            note=f"eq 5.6 at 45 ft, tau = {LAW_3D.delay:g} s",
        ),
        Row(
            "hoist_45ft_decay_scaled_delay_per_s",
            -stability.rightmost_root(LAW_3D.gain, scaled, w45, 0.0).real,
            "1/s",
            note=f"tau = {scaled:.3g} s = 2.5 s sqrt(l / l_0)",
        ),
        Row(
            "hoist_89ft_decay_per_s",
            -stability.rightmost_root(
                LAW_3D.gain, LAW_3D.delay, crane.cargo.natural_frequency, 0.0
            ).real,
            "1/s",
        ),
    ]

    fig, axes = plt.subplots(4, 1, figsize=(9, 11))
    for name, run in resonant.items():
        axes[0].plot(run.t, run.theta, lw=0.8, label=name)
        axes[1].plot(run.t, run.phi, lw=0.8, label=name)
    axes[0].set_ylabel("theta [rad]")
    axes[1].set_ylabel("phi_c [rad]")
    axes[0].set_title("(a) in-plane swing, resonant oblique sea, boom slewed 45 deg")
    axes[1].set_title("(b) out-of-plane swing")
    axes[0].legend(loc="upper left", fontsize=8)
    for name, run in slews.items():
        axes[2].plot(run.t, total_swing(run), lw=0.8, label=name)
    axes[2].set_title("(c) swing from the vertical, operator slew 90 deg in 30 s")
    axes[2].set_ylabel("swing [rad]")
    axes[2].legend(loc="upper right", fontsize=8)
    axes[3].plot(hoisted.t, hoisted.theta, lw=0.8, label="theta")
    axes[3].plot(hoisted.t, hoisted.phi, lw=0.8, label="phi_c")
    twin = axes[3].twinx()
    twin.plot(hoisted.t, hoisted.l, "k--", lw=0.8)
    twin.set_ylabel("l [m] (dashed)")
    axes[3].set_title("(d) hoist 89 ft to 45 ft under control, Fig 6.5's sea")
    axes[3].set_ylabel("angle [rad]")
    axes[3].legend(loc="upper left", fontsize=8)
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.set_xlabel("time [s]")
    fig.tight_layout()
    save_figure(fig, out, "crane3d", result)
    runs = {f"resonant_{k}": v for k, v in resonant.items()}
    runs.update({f"slew_{k}": v for k, v in slews.items()})
    runs["hoist"] = hoisted
    save_runs(out, "crane3d", runs, result, csv=False)
    if animate:
        for stem, run, which, title in (
            (
                "animation_crane3d_uncontrolled.html",
                resonant["uncontrolled"],
                slewed,
                "3-D crane, resonant oblique sea, uncontrolled",
            ),
            (
                "animation_crane3d_controlled.html",
                resonant["luff_and_slew_laws"],
                slewed,
                "3-D crane, resonant oblique sea, luff and slew laws",
            ),
            (
                "animation_crane3d_slew.html",
                slews["uncontrolled"],
                crane,
                "3-D crane, operator slew 90 deg in 30 s, uncontrolled",
            ),
        ):
            result.files.append(crane3d_animation(run, which, out / stem, title=title).name)
    return result


def run(out="results") -> list[FigureResult]:
    return [checks(out), cases(out)]


main = script_main(run, __doc__)
