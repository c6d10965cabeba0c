"""The scale-model experiment on the platform: Figs 6.4 and 6.6 and the sensor study, from one
set of runs (the controlled run with the realistic sensors serves Fig 6.6 and the study; the
uncontrolled resonant run serves Figs 6.4 and 6.6).

Fig 6.4: the uncontrolled scale model, roll 1 deg at 0.5 Hz and heave 0.5 in at 1.0 Hz (the
pendulum's 0.495 Hz and twice it), boom held by its servo, realistic sensors; then both
frequencies detuned by 15 %. The thesis stopped the resonant experiment after about 15 s, "the
cargo about to hit the boom". A run stops when the cargo's centre comes within the clearance
of the boom (``builders.StrikeMonitor``); whether and when it strikes depends on the boom's luff
angle,
which the thesis does not give, so the run is repeated with the boom at 60 deg.

Fig 6.6: controlled (k = 0.5, tau = 0.55 s) against uncontrolled, with the experiment's
sensors; the thesis's experiment stayed near 0.10 rad, its boom moving 0.14 rad peak-to-peak.

Sensor study: the controlled amplitude with ideal sensors, with each of the 20 samples/s tilt
sensor, the quantized encoders and the boom motor's friction (the dead zone) alone, and with
all of them: a test of the thesis's explanation (ch 7) of why the experiment did worse than
the simulation.
"""

from __future__ import annotations

import numpy as np

from cranedrake import params
from cranedrake.builders import build_scale_experiment
from cranedrake.figures._common import (
    FigureResult,
    Row,
    finish_time_panels,
    output_dir,
    plot_cable_and_boom,
    plt,
    save_figure,
    save_runs,
    script_main,
)
from cranedrake.metrics import peak, peak_to_peak
from cranedrake.units import deg

UNCONTROLLED_HORIZON = 40.0  # s
CONTROLLED_HORIZON = 30.0  # s
REAL = params.Sensors()
SENSOR_CASES = {
    "ideal": params.Sensors.ideal(),
    "tilt_20Hz": params.Sensors(REAL.tilt_sample_rate, None, 0.0),
    "quantized_encoders": params.Sensors(None, REAL.encoder_resolution, 0.0),
    "friction": params.Sensors(None, None, REAL.friction),
    "all": REAL,
}


def run_experiment(
    horizon, controlled: bool, sensors=None, detuning: float = 0.0, crane=None, theta0: float = 0.0
):
    crane = params.scale_model() if crane is None else crane
    sensors = REAL if sensors is None else sensors
    feedback = params.SCALE_CONTROL if controlled else None
    handles = build_scale_experiment(
        crane, params.scale_model_resonant_motion(detuning), feedback, sensors
    )
    return handles.simulate(horizon, theta0=theta0)


def _first_time_above(run, level):
    above = np.nonzero(np.abs(run.theta) >= level)[0]
    return float(run.t[above[0]]) if above.size else None


def run(
    out="results",
    uncontrolled_horizon: float = UNCONTROLLED_HORIZON,
    controlled_horizon: float = CONTROLLED_HORIZON,
) -> list[FigureResult]:
    out = output_dir(out)
    resonant = run_experiment(uncontrolled_horizon, controlled=False)
    detuned = run_experiment(uncontrolled_horizon, controlled=False, detuning=0.15)
    steep = run_experiment(
        uncontrolled_horizon, controlled=False, crane=params.scale_model(luff_angle=deg(60))
    )
    study = {
        name: run_experiment(controlled_horizon, controlled=True, sensors=s)
        for name, s in SENSOR_CASES.items()
    }

    # Fig 6.4
    r64 = FigureResult("fig6_4", "uncontrolled scale model on the platform", uncontrolled_horizon)
    r64.rows = [
        Row(
            "strike_time_s",
            resonant.strike_time,
            "s",
            thesis=15.0,
            note="boom at 30 deg; none: no strike within the horizon",
        ),
        Row("peak_resonant_rad", peak(resonant.theta), "rad"),
        Row(
            "time_to_0.45_rad_s",
            _first_time_above(resonant, 0.45),
            "s",
            note="the swing the thesis's Fig 6.4a reaches",
        ),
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
    finish_time_panels(
        fig,
        axes,
        "cable angle theta [rad]",
        "Fig 6.4: uncontrolled scale model on the platform (realistic sensors)",
    )
    save_figure(fig, out, "fig6_4", r64)
    save_runs(
        out, "fig6_4", {"resonant": resonant, "detuned": detuned, "luff60": steep}, r64, csv=False
    )

    # Fig 6.6: the study's realistic run against the resonant run over the same horizon.
    ctl = study["all"]
    late = ctl.t >= controlled_horizon / 2
    unc_window = resonant.t <= controlled_horizon
    r66 = FigureResult("fig6_6", "controlled scale model on the platform", controlled_horizon)
    r66.rows = [
        Row(
            "peak_controlled_rad",
            peak(ctl.theta),
            "rad",
            thesis=0.10,
            note="realistic sensors; thesis: experiment",
        ),
        Row("steady_controlled_rad", peak(ctl.theta[late]), "rad", note="second half"),
        Row("boom_pp_rad", peak_to_peak(ctl.t, ctl.beta), "rad", thesis=0.14),
        Row("peak_uncontrolled_rad", peak(resonant.theta[unc_window]), "rad"),
    ]
    fig = plot_cable_and_boom(
        ctl, resonant, "Fig 6.6: scale model on the platform, k = 0.5, tau = 0.55 s"
    )
    fig.axes[0].set_xlim(0, controlled_horizon)
    save_figure(fig, out, "fig6_6", r66)
    save_runs(out, "fig6_6", {"controlled": ctl, "uncontrolled": resonant}, r66, csv=False)

    # Sensor study
    rs = FigureResult(
        "sensor_study", "controlled amplitude: ideal vs realistic sensors", controlled_horizon
    )
    for name, run_ in study.items():
        steady = peak(run_.theta[run_.t >= controlled_horizon / 2])
        rs.rows.append(
            Row(
                f"steady_amplitude_{name}_rad",
                steady,
                "rad",
                thesis=0.10 if name == "all" else None,
                note="second half of the run",
            )
        )
    for name, run_ in study.items():
        rs.rows.append(Row(f"boom_pp_{name}_rad", peak_to_peak(run_.t, run_.beta), "rad"))
    fig, ax = plt.subplots(figsize=(9, 4.5))
    for name, run_ in study.items():
        ax.plot(run_.t, run_.theta, lw=0.8, label=name)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("cable angle theta [rad]")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper right", fontsize=8)
    ax.set_title("Controlled scale model: ideal and realistic sensors")
    save_figure(fig, out, "sensor_study", rs)
    return [r64, r66, rs]


main = script_main(run, __doc__)
