"""Fig 6.4: the uncontrolled scale model on the platform, at the resonances and detuned.

Roll 1 deg at 0.5 Hz and heave 0.5 in at 1.0 Hz (the pendulum's 0.495 Hz and twice it), the
boom held by its servo, realistic sensors; then both frequencies detuned by 15 %. The thesis
stopped the resonant experiment after about 15 s, "the cargo about to hit the boom". A run
stops when the cargo's centre comes within the clearance of the boom (``diagrams``). Whether
and when it strikes depends on the boom's luff angle, which the thesis does not give: the run
is repeated with the boom at 60 deg.
"""

from __future__ import annotations

import numpy as np

from .. import params
from ..metrics import peak
from ..units import deg
from ._common import FigureResult, Row, output_dir, plt, save_figure, script_main
from ._experiment import run_experiment

HORIZON = 40.0  # s


def _first_time_above(run, level):
    above = np.nonzero(np.abs(run.theta) >= level)[0]
    return float(run.t[above[0]]) if above.size else None


def run(out="results", horizon: float = HORIZON) -> FigureResult:
    out = output_dir(out)
    resonant = run_experiment(horizon, controlled=False)
    detuned = run_experiment(horizon, controlled=False, detuning=0.15)
    steep = run_experiment(horizon, controlled=False, crane=params.scale_model(luff_angle=deg(60)))
    result = FigureResult("fig6_4", "uncontrolled scale model on the platform", horizon)
    result.rows = [
        Row("strike_time_s", resonant.strike_time, "s", thesis=15.0,
            note="boom at 30 deg; none: no strike within the horizon"),
        Row("peak_resonant_rad", peak(resonant.theta), "rad"),
        Row("time_to_0.45_rad_s", _first_time_above(resonant, 0.45), "s",
            note="the swing the thesis's Fig 6.4a reaches"),
        Row("peak_detuned_rad", peak(detuned.theta), "rad", note="bounded"),
        Row("strike_time_luff60_s", steep.strike_time, "s", note="the same, boom at 60 deg"),
    ]
    fig, axes = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    axes[0].plot(resonant.t, resonant.theta, lw=0.8, label="boom at 30 deg")
    axes[0].plot(steep.t, steep.theta, lw=0.8, label="boom at 60 deg")
    for r in (resonant, steep):
        if r.strike_time is not None:
            axes[0].axvline(r.strike_time, color="r", ls=":", lw=0.8)
    axes[0].legend(loc="upper left")
    axes[0].set_title("(a) at the resonant frequencies (dotted: the cargo strikes the boom)")
    axes[1].plot(detuned.t, detuned.theta, lw=0.8)
    axes[1].set_title("(b) detuned by 15 %")
    for ax in axes:
        ax.set_ylabel("cable angle theta [rad]")
        ax.grid(alpha=0.3)
    axes[1].set_xlabel("time [s]")
    fig.suptitle("Fig 6.4: uncontrolled scale model on the platform (realistic sensors)")
    save_figure(fig, out, "fig6_4", result)
    np.savez_compressed(out / "fig6_4.npz", **{f"{n}.{k}": v for n, r in
                                                (("resonant", resonant), ("detuned", detuned),
                                                 ("luff60", steep)) for k, v in r.arrays.items()})
    result.files.append("fig6_4.npz")
    return result


main = script_main(run, __doc__)
