"""Fig 6.6: the controlled scale model on the platform (k = 0.5, tau = 0.55 s) against the
uncontrolled one, at the resonances, with the experiment's sensors; and the boom angle.

The thesis's experiment: bounded near 0.10 rad; the boom's peak-to-peak about 0.14 rad.
"""

from __future__ import annotations

import numpy as np

from ..metrics import peak, peak_to_peak
from ._common import FigureResult, Row, output_dir, plt, save_figure, script_main
from ._experiment import run_experiment

HORIZON = 30.0  # s


def run(out="results", horizon: float = HORIZON) -> FigureResult:
    out = output_dir(out)
    ctl = run_experiment(horizon, controlled=True)
    unc = run_experiment(horizon, controlled=False)
    late = ctl.t >= horizon / 2
    result = FigureResult("fig6_6", "controlled scale model on the platform", horizon)
    result.rows = [
        Row("peak_controlled_rad", peak(ctl.theta), "rad", thesis=0.10,
            note="realistic sensors; thesis: experiment"),
        Row("steady_controlled_rad", peak(ctl.theta[late]), "rad", note="second half"),
        Row("boom_pp_rad", peak_to_peak(ctl.t, ctl.beta), "rad", thesis=0.14),
        Row("peak_uncontrolled_rad", peak(unc.theta), "rad"),
    ]
    fig, axes = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    axes[0].plot(unc.t, unc.theta, "--", lw=0.8, label="uncontrolled")
    axes[0].plot(ctl.t, ctl.theta, lw=1.0, label="controlled")
    axes[0].legend(loc="upper left")
    axes[0].set_ylabel("cable angle theta [rad]")
    axes[0].set_title("(a) cable angle")
    axes[1].plot(ctl.t, ctl.beta, lw=0.8)
    axes[1].set_ylabel("boom angle beta [rad]")
    axes[1].set_title("(b) boom angle relative to the deck, controlled")
    axes[1].set_xlabel("time [s]")
    for ax in axes:
        ax.grid(alpha=0.3)
    fig.suptitle("Fig 6.6: scale model on the platform, k = 0.5, tau = 0.55 s")
    save_figure(fig, out, "fig6_6", result)
    np.savez_compressed(out / "fig6_6.npz", **{f"{n}.{k}": v for n, r in
                                                (("controlled", ctl), ("uncontrolled", unc))
                                                for k, v in r.arrays.items()})
    result.files.append("fig6_6.npz")
    return result


main = script_main(run, __doc__)
