"""Fig 6.5: the controlled T-ACS crane against the uncontrolled one, at the resonances.

Roll 1 deg at 0.096 Hz and heave 1 ft at 0.19 Hz (the pendulum's f0 and 2 f0); k = 0.05,
tau = 2.5 s; the boom driven by its PID toward the law's reference (section 6.4). The
uncontrolled crane has its boom fixed on the deck. The thesis reports a peak reduction of
98.8 % and a boom peak-to-peak of 0.06 rad relative to the ship. The run with an ideal boom
(one that follows the law exactly) is shown too: it separates the law's effect from the
boom servo's tracking error.
"""

from __future__ import annotations

from .. import params
from ..builders import BoomDrive, build_crane_diagram
from ..metrics import peak, peak_to_peak, reduction_pct
from ..report import crane_animation
from ._common import (FigureResult, Row, output_dir, plot_cable_and_boom, save_figure, save_runs,
                      script_main)

HORIZON = 600.0  # s, about 57 pendulum periods


def run(out="results", horizon: float = HORIZON, animate: bool = True) -> FigureResult:
    """Also saves the 3D animations of both runs (``report.crane_animation``) if ``animate``."""
    out = output_dir(out)
    crane = params.tacs1()
    motion = params.tacs1_resonant_motion(crane)
    law = params.TACS_CONTROL
    runs = {
        "uncontrolled": build_crane_diagram(crane, motion, None, BoomDrive.FIXED,
                                            log_period=law.sample_period).simulate(horizon),
        "controlled": build_crane_diagram(crane, motion, law, BoomDrive.PID).simulate(horizon),
        "controlled_ideal_boom": build_crane_diagram(crane, motion, law,
                                                     BoomDrive.IDEAL).simulate(horizon),
    }
    p_unc = peak(runs["uncontrolled"].theta)
    p_con = peak(runs["controlled"].theta)
    ctl = runs["controlled"]
    result = FigureResult("fig6_5", "controlled (k = 0.05, tau = 2.5 s) vs uncontrolled T-ACS",
                          horizon)
    result.rows = [
        Row("peak_uncontrolled_rad", p_unc, "rad"),
        Row("peak_controlled_rad", p_con, "rad", note="boom on its PID"),
        Row("peak_reduction_pct", reduction_pct(p_unc, p_con), "%", thesis=98.8),
        Row("boom_relative_pp_rad", peak_to_peak(ctl.t, ctl.beta), "rad", thesis=0.06),
        Row("peak_controlled_ideal_boom_rad", peak(runs["controlled_ideal_boom"].theta), "rad",
            note="boom follows the law exactly"),
        Row("peak_boom_torque_MNm", peak(ctl.torque - ctl.torque[0]) / 1e6, "MN m",
            note="largest change from the holding torque"),
    ]
    fig = plot_cable_and_boom(ctl, runs["uncontrolled"],
                              "Fig 6.5: T-ACS crane at the resonant frequencies")
    save_figure(fig, out, "fig6_5", result)
    save_runs(out, "fig6_5", runs, result)
    if animate:
        for name in ("uncontrolled", "controlled"):
            path = crane_animation(runs[name], crane, out / f"animation_tacs_{name}.html",
                                   title=f"T-ACS crane, {name} (Fig 6.5)")
            result.files.append(path.name)
    return result


main = script_main(run, __doc__)
