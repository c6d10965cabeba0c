"""Fig 6.7: the controlled crane, forced at its resonances, released from a large cable angle.

The thesis (section 6.5) reports that the large pendulations die down to a small steady
oscillation within 5 or 6 periods, in simulation and in the experiment. With the T-ACS gains
(k = 0.05, tau = 2.5 s) the linear damping ratio is only about 0.026, so the run is repeated
with the scale model's (l = 3.33 ft, mu = 0.01 1/s, k = 0.5, tau = 0.55 s; roll 1 deg at
0.5 Hz, heave 0.5 in at 1.0 Hz). Both booms are driven by their PID; the scale model is also
run with an ideal boom. Each reports the pendulum periods until the cable-angle envelope
stays within twice its final steady amplitude (``metrics.settling``).
"""

from __future__ import annotations

from cranedrake import params
from cranedrake.builders import BoomDrive, build_crane_diagram
from cranedrake.figures._common import (
    FigureResult,
    Row,
    output_dir,
    plt,
    save_figure,
    save_runs,
    script_main,
)
from cranedrake.metrics import settling

THETA0 = 0.3  # rad (17 deg): the released cable angle
HORIZON_TACS = 600.0  # s, 57 periods of 10.4 s
HORIZON_SCALE = 60.0  # s, 30 periods of 2.02 s


def run(
    out="results", horizon_tacs: float = HORIZON_TACS, horizon_scale: float = HORIZON_SCALE
) -> FigureResult:
    out = output_dir(out)
    tacs, scale = params.tacs1(), params.scale_model()
    tacs_motion = params.tacs1_resonant_motion(tacs)
    scale_motion = params.scale_model_resonant_motion()
    runs = {
        "tacs": build_crane_diagram(tacs, tacs_motion, params.TACS_CONTROL, BoomDrive.PID).simulate(
            horizon_tacs, THETA0
        ),
        "scale": build_crane_diagram(
            scale, scale_motion, params.SCALE_CONTROL, BoomDrive.PID
        ).simulate(horizon_scale, THETA0),
        "scale_ideal_boom": build_crane_diagram(
            scale, scale_motion, params.SCALE_CONTROL, BoomDrive.IDEAL
        ).simulate(horizon_scale, THETA0),
    }
    periods = {
        "tacs": tacs.cargo.period,
        "scale": scale.cargo.period,
        "scale_ideal_boom": scale.cargo.period,
    }
    settle = {name: settling(run.t, run.theta, periods[name]) for name, run in runs.items()}
    result = FigureResult(
        "fig6_7", f"controlled response released from theta0 = {THETA0} rad", horizon_tacs
    )
    result.rows = [
        Row(
            "settle_periods_tacs",
            settle["tacs"]["settle_periods"],
            "periods",
            thesis=5.5,
            note="k = 0.05, tau = 2.5 s; thesis: 5 or 6",
        ),
        Row("final_amplitude_tacs_rad", settle["tacs"]["final_amplitude"], "rad"),
        Row(
            "settle_periods_scale",
            settle["scale"]["settle_periods"],
            "periods",
            thesis=5.5,
            note="k = 0.5, tau = 0.55 s; thesis: 5 or 6",
        ),
        Row("final_amplitude_scale_rad", settle["scale"]["final_amplitude"], "rad"),
        Row(
            "settle_periods_scale_ideal_boom",
            settle["scale_ideal_boom"]["settle_periods"],
            "periods",
            note="ideal boom: decays to nothing, 1 % floor",
        ),
        Row("theta0_rad", THETA0, "rad"),
        Row("horizon_scale_s", horizon_scale, "s"),
    ]
    fig, axes = plt.subplots(2, 1, figsize=(9, 6))
    axes[0].plot(runs["tacs"].t, runs["tacs"].theta, lw=0.8)
    axes[0].set_title("(a) T-ACS, k = 0.05, tau = 2.5 s")
    axes[1].plot(runs["scale"].t, runs["scale"].theta, lw=0.8, label="PID boom")
    axes[1].plot(
        runs["scale_ideal_boom"].t, runs["scale_ideal_boom"].theta, "--", lw=0.8, label="ideal boom"
    )
    axes[1].legend(loc="upper right")
    axes[1].set_title("(b) scale model, k = 0.5, tau = 0.55 s")
    for ax, name in zip(axes, ("tacs", "scale")):
        thr = settle[name]["threshold"]
        ax.axhline(thr, color="k", lw=0.5, ls=":")
        ax.axhline(-thr, color="k", lw=0.5, ls=":")
        ax.axvline(settle[name]["settle_time_s"], color="r", lw=0.7, ls=":")
        ax.set_ylabel("cable angle theta [rad]")
        ax.set_xlabel("time [s]")
        ax.grid(alpha=0.3)
    fig.suptitle(
        "Fig 6.7: controlled response to a large initial disturbance "
        "(dotted: settling threshold and time)"
    )
    fig.tight_layout()
    save_figure(fig, out, "fig6_7", result)
    save_runs(out, "fig6_7", runs, result)
    return result


main = script_main(run, __doc__)
