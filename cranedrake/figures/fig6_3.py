"""Fig 6.3: the uncontrolled T-ACS crane, excited at its resonances and detuned by 15 %.

Roll 1 deg at the pendulum's natural frequency (primary resonance) and heave 1 ft at twice
it (principal parametric resonance), boom fixed on the deck, no damping (section 6.3). Then
both frequencies detuned by 15 %: the thesis reports the peak cut by about 80 %. The thesis
does not say in which direction it detuned, so both are run; +15 % is the headline.
"""

from __future__ import annotations

from cranedrake import params
from cranedrake.builders import BoomDrive, build_crane_diagram
from cranedrake.figures._common import (
    FigureResult,
    Row,
    finish_time_panels,
    output_dir,
    plt,
    save_figure,
    save_runs,
    script_main,
)
from cranedrake.metrics import peak, reduction_pct

HORIZON = 600.0  # s, about 57 pendulum periods
DETUNING = 0.15


def run(out="results", horizon: float = HORIZON) -> FigureResult:
    out = output_dir(out)
    crane = params.tacs1()
    runs = {}
    for name, detuning in (
        ("resonant", 0.0),
        ("detuned_above", DETUNING),
        ("detuned_below", -DETUNING),
    ):
        motion = params.tacs1_resonant_motion(crane, detuning)
        handles = build_crane_diagram(crane, motion, None, BoomDrive.FIXED, log_period=0.01)
        runs[name] = handles.simulate(horizon)
    p_res = peak(runs["resonant"].theta)
    p_up = peak(runs["detuned_above"].theta)
    p_dn = peak(runs["detuned_below"].theta)
    result = FigureResult("fig6_3", "uncontrolled T-ACS, resonant and detuned excitation", horizon)
    result.rows = [
        Row("peak_resonant_rad", p_res, "rad", note="roll 1 deg at f0, heave 1 ft at 2 f0"),
        Row(
            "min_boom_clearance_resonant_m",
            runs["resonant"].events["min_boom_clearance_m"],
            "m",
            note="cargo centre to boom centre line; an 8 ft container is 1.22 m half-high",
        ),
        Row("peak_detuned_rad", p_up, "rad", note="both frequencies +15 %"),
        Row("detuned_reduction_pct", reduction_pct(p_res, p_up), "%", thesis=80.0),
        Row("peak_detuned_below_rad", p_dn, "rad", note="both frequencies -15 %"),
        Row("detuned_below_reduction_pct", reduction_pct(p_res, p_dn), "%", thesis=80.0),
    ]
    fig, axes = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    axes[0].plot(runs["resonant"].t, runs["resonant"].theta, lw=0.8)
    axes[0].set_title("(a) excitation at the resonant frequencies")
    for name, label in (("detuned_above", "+15 %"), ("detuned_below", "-15 %")):
        axes[1].plot(runs[name].t, runs[name].theta, lw=0.8, label=label)
    axes[1].set_title("(b) excitation detuned by 15 %")
    axes[1].legend(loc="upper right")
    finish_time_panels(
        fig,
        axes,
        "cable angle theta [rad]",
        "Fig 6.3: uncontrolled T-ACS crane (boom fixed, no damping)",
    )
    save_figure(fig, out, "fig6_3", result)
    save_runs(out, "fig6_3", runs, result)
    return result


main = script_main(run, __doc__)
