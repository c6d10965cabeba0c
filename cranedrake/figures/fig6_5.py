"""Fig 6.5: the controlled T-ACS crane against the uncontrolled one, at the resonances.

Roll 1 deg at 0.096 Hz and heave 1 ft at 0.19 Hz (the pendulum's f0 and 2 f0); k = 0.05,
tau = 2.5 s; the boom driven by its PID toward the law's reference (section 6.4). The
uncontrolled crane has its boom fixed on the deck. The thesis reports a peak reduction of
98.8 % and a boom peak-to-peak of 0.06 rad relative to the ship. The run with an ideal boom
(one that follows the law exactly) is shown too: it separates the law's effect from the
boom servo's tracking error. Started at theta = 0 an ideal boom would keep the cable exactly
still (theta = 0 solves the equations when the tip is held), so the ideal-boom runs start from
1e-3 rad: on a still ship the swing decays at the rate of the loop's rightmost characteristic
root; in the resonant sea the heave at twice the pendulum's frequency pumps it
parametrically and it decays more slowly. The boom's motion is split into the part that
cancels the roll and the rest.

The same run with the thesis's other boom drive, computed torque (eq 5.15,
``BoomDrive.COMPUTED_TORQUE``), on the same ideal sensors, is reported under
``computed_torque`` (``entries``) beside the PID's.
"""

from __future__ import annotations

import numpy as np

from cranedrake import params
from cranedrake.builders import BoomDrive, build_crane_diagram
from cranedrake.figures._common import (
    FigureResult,
    Row,
    output_dir,
    plot_cable_and_boom,
    save_figure,
    save_runs,
    script_main,
)
from cranedrake.files.report import crane_animation
from cranedrake.metrics import log_decrement, peak, peak_to_peak, reduction_pct
from cranedrake.params import ShipMotion
from cranedrake.physics.kinematics import luff_for_tip_x
from cranedrake.stability.linearization import sampled_rightmost_root

HORIZON = 600.0  # s, about 57 pendulum periods
SEED = 1e-3  # rad: the ideal-boom runs start here (theta = 0 would be an exact solution)


def run(out="results", horizon: float = HORIZON, animate: bool = True) -> FigureResult:
    """Also saves the 3D animations of both runs (``report.crane_animation``) if ``animate``."""
    out = output_dir(out)
    crane = params.tacs1()
    motion = params.tacs1_resonant_motion(crane)
    law = params.TACS_CONTROL
    ideal = build_crane_diagram(crane, motion, law, BoomDrive.IDEAL)
    runs = {
        "uncontrolled": build_crane_diagram(
            crane, motion, None, BoomDrive.FIXED, log_period=law.sample_period
        ).simulate(horizon),
        "controlled": build_crane_diagram(crane, motion, law, BoomDrive.PID).simulate(horizon),
        "controlled_ideal_boom": ideal.simulate(horizon, theta0=SEED),
        "ideal_boom_still_ship": build_crane_diagram(
            crane, ShipMotion(), law, BoomDrive.IDEAL
        ).simulate(horizon, theta0=SEED),
        "controlled_computed_torque": build_crane_diagram(
            crane, motion, law, BoomDrive.COMPUTED_TORQUE
        ).simulate(horizon),
    }
    p_unc = peak(runs["uncontrolled"].theta)
    p_con = peak(runs["controlled"].theta)
    ctl = runs["controlled"]
    root = sampled_rightmost_root(crane, law, BoomDrive.IDEAL).root
    # The boom's motion in two parts: what cancels the roll (eq 5.14 with theta(t - tau) = 0)
    # and the rest (the feedback of the cable angle, and the servo's tracking error).
    b = crane.boom
    roll_part = luff_for_tip_x(
        (b.nominal_tip_x, 0.0, 0.0),
        (ctl.roll, ctl.roll_rate, ctl.roll_acceleration),
        b.pivot_distance,
        b.pivot_angle,
        b.length,
    )[0]
    result = FigureResult(
        "fig6_5", "controlled (k = 0.05, tau = 2.5 s) vs uncontrolled T-ACS", horizon
    )
    result.rows = [
        Row("peak_uncontrolled_rad", p_unc, "rad"),
        Row(
            "min_boom_clearance_uncontrolled_m",
            runs["uncontrolled"].events["min_boom_clearance_m"],
            "m",
            note="cargo centre to boom centre line",
        ),
        Row("min_boom_clearance_controlled_m", ctl.events["min_boom_clearance_m"], "m"),
        Row("peak_controlled_rad", p_con, "rad", note="boom on its PID"),
        Row("peak_reduction_pct", reduction_pct(p_unc, p_con), "%", thesis=98.8),
        Row("boom_relative_pp_rad", peak_to_peak(ctl.t, ctl.beta), "rad", thesis=0.06),
        Row(
            "boom_roll_compensation_pp_rad",
            float(np.ptp(roll_part)),
            "rad",
            note="the part of the boom's motion that cancels the roll (eq 5.14, theta = 0)",
        ),
        Row(
            "boom_feedback_pp_rad",
            float(np.ptp(ctl.beta - roll_part)),
            "rad",
            note="the rest: cable-angle feedback and servo tracking error",
        ),
        Row(
            "ideal_boom_seeded_final_rad",
            peak(
                runs["controlled_ideal_boom"].theta[runs["controlled_ideal_boom"].t >= horizon - 60]
            ),
            "rad",
            note=f"boom follows the law exactly, released from {SEED} rad: last 60 s",
        ),
        Row(
            "ideal_boom_decay_per_s",
            log_decrement(runs["controlled_ideal_boom"].t, runs["controlled_ideal_boom"].theta)[
                "sigma"
            ],
            "1/s",
            note="measured, in this sea: the heave at 2 f0 pumps it (parametric)",
        ),
        Row(
            "ideal_boom_decay_still_ship_per_s",
            log_decrement(runs["ideal_boom_still_ship"].t, runs["ideal_boom_still_ship"].theta)[
                "sigma"
            ],
            "1/s",
            note="measured, on a still ship",
        ),
        Row(
            "rightmost_root_decay_per_s",
            -root.real,
            "1/s",
            note="-Re s of the sampled loop (Drake linearization)",
        ),
        Row(
            "peak_boom_torque_MNm",
            peak(ctl.torque - ctl.torque[0]) / 1e6,
            "MN m",
            note="largest change from the holding torque",
        ),
        Row(
            "ct_peak_reduction_pct",
            reduction_pct(p_unc, peak(runs["controlled_computed_torque"].theta)),
            "%",
            note="the boom on computed torque (eq 5.15), ideal sensors",
        ),
    ]
    fig = plot_cable_and_boom(
        ctl, runs["uncontrolled"], "Fig 6.5: T-ACS crane at the resonant frequencies"
    )
    save_figure(fig, out, "fig6_5", result)
    save_runs(out, "fig6_5", runs, result)
    if animate:
        for name in ("uncontrolled", "controlled"):
            path = crane_animation(
                runs[name],
                crane,
                out / f"animation_tacs_{name}.html",
                title=f"T-ACS crane, {name} (Fig 6.5)",
            )
            result.files.append(path.name)
    return result


def entries(out="results") -> list:
    """The reproduce entry: ``fig6_5``, and the computed-torque drive's peak reduction on this
    run beside the PID's under ``computed_torque`` (merged with the scale model's rows of
    ``figures.experiment_model``)."""
    result = run(out)
    rows = {r.key: r for r in result.rows}
    ct = FigureResult("computed_torque", "the computed-torque boom drive (eq 5.15)", None)
    ct.rows = [
        Row(
            "tacs_peak_reduction_pct",
            rows["ct_peak_reduction_pct"].computed,
            "%",
            note="Fig 6.5's 600 s, ideal sensors",
        ),
        Row(
            "tacs_peak_reduction_pct_pid",
            rows["peak_reduction_pct"].computed,
            "%",
            thesis=98.8,
            note="the PID there (fig6_5.peak_reduction_pct)",
        ),
    ]
    result.rows = [r for r in result.rows if r.key != "ct_peak_reduction_pct"]
    return [result, ct]


main = script_main(entries, __doc__)
