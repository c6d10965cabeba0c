"""Fig 2.3: the Carpal wrist's workspace: the largest deck tilt reachable in every direction
against the plunge ratio R_d, for the base-to-leg ratio of Fig 2.3 (R_b = 0.667) and the
platform's (R_b = 0.375).

Under the model of ``carpal_wrist`` (closure of each leg with the midplane; no joint limits or
leg interference), the tilt is limited only near full plunge.
"""

from __future__ import annotations

import numpy as np

from cranedrake.figures._common import FigureResult, Row, output_dir, plt, save_figure, script_main
from cranedrake.params import PLATFORM_WRIST, CarpalWrist
from cranedrake.physics.carpal_wrist import max_tilt


def run(out="results", points: int = 40) -> FigureResult:
    out = output_dir(out)
    result = FigureResult("fig2_3", "Carpal-wrist workspace: reachable tilt vs plunge ratio", None)
    ratios = np.linspace(0.05, 0.99, points)
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    arrays = {"plunge_ratio": ratios}
    for rb in (0.667, PLATFORM_WRIST.base_ratio):
        wrist = CarpalWrist(PLATFORM_WRIST.leg_length, rb, PLATFORM_WRIST.home_plunge_ratio)
        tilt = np.degrees([max_tilt(wrist, r) for r in ratios])
        ax.plot(ratios, tilt, label=f"R_b = {rb}")
        arrays[f"max_tilt_deg_Rb_{rb}"] = tilt
        home = np.degrees(max_tilt(wrist, PLATFORM_WRIST.home_plunge_ratio))
        result.rows.append(
            Row(
                f"max_tilt_at_home_plunge_deg_Rb_{rb}",
                float(home),
                "deg",
                note=f"R_d = {PLATFORM_WRIST.home_plunge_ratio}",
            )
        )
    ax.axvline(PLATFORM_WRIST.home_plunge_ratio, color="k", lw=0.6, ls=":")
    ax.set_xlabel("plunge ratio R_d = p_d / leg length")
    ax.set_ylabel("largest tilt reachable in every direction [deg]")
    ax.set_ylim(0, 90)
    ax.grid(alpha=0.3)
    ax.legend()
    ax.set_title("Fig 2.3: Carpal-wrist workspace (dotted: the platform's home plunge)")
    save_figure(fig, out, "fig2_3", result, arrays)
    return result


main = script_main(run, __doc__)
