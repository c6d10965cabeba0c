"""Beyond the thesis: the T-ACS crane on the ``tacs1_proxy`` ship in sea state 4.

Sea state 4 (Hs 1.88 m, Tp 8.8 s, JONSWAP gamma 3.3), long-crested beam seas from port
(heading 90 deg, MSS), the ship at rest; the crane is T-ACS crane 2 (pedestal
``params.TACS_CRANE2_POSITION``) with the thesis's gains (k = 0.05, tau = 2.5 s), the boom on its
PID. The cargo's damping in a real sea is the named ASSUMPTION
``params.REAL_SEA_CARGO_DAMPING`` (1e-3 1/s; the thesis's T-ACS has none).

Reported: the checks of the sea and the ship (the significant height recovered from a long
realisation, the proxy's roll period, the S175 data's sway-RAO consistency); the linear
frequency-domain estimate against the nonlinear diagram at a small sea (Hs 0.5 m, ideal boom,
the same realisation); and the significant swing (2 sigma) in sea state 4, uncontrolled and
controlled: from one realisation through the nonlinear model, and from the spectrum through
the linear model (the expected value, which a single realisation scatters about, since the
lightly damped pendulum's resonance is narrower than the components' spacing), with the linear
estimate's dependence on the assumed damping.

The two sea-state-4 runs are the batch engine's (``lanes.planar``: the diagram's own functions
and stepping, Drake's RK3 at fixed steps of the delay's sample period, tested against the
diagram to round-off in ``tests/test_batch.py``): this entry reports their numbers, not the
diagram's wiring, which the other entries show. The small-sea check keeps the diagram (its
ideal boom is a drive the lanes do not have).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from cranedrake import params
from cranedrake.builders import BoomDrive, build_crane_diagram
from cranedrake.figures._common import (
    FigureResult,
    Row,
    finish_time_panels,
    output_dir,
    plt,
    save_figure,
    script_main,
)
from cranedrake.lanes.planar import Lane, run_batch
from cranedrake.metrics import SEA_STATISTICS_FROM, window
from cranedrake.metrics import significant as significant_amplitude
from cranedrake.seas import SeaState, realise, s175, tacs1_proxy
from cranedrake.seas.linear import significant_swing, significant_swing_spectral
from cranedrake.seas.rao import DOFS, at_point, s175_hydrodynamics
from cranedrake.seas.ship_motion import crane_motion, significant_motion

HORIZON = 1200.0  # s: 115 pendulum periods
TRANSIENT = SEA_STATISTICS_FROM  # s left out of the statistics: the runs start at rest (a
# sea scenario's default statistics_from_s, so that simulate prints these figures)
SS4 = SeaState(hs=1.88, tp=8.8, heading=math.pi / 2)
SMALL = SeaState(hs=0.5, tp=8.8, heading=math.pi / 2)
DAMPINGS = (5e-4, 1e-3, 1e-2)


def _crane(mu: float) -> params.Crane:
    base = params.tacs1()
    return params.design_crane(
        base.boom, params.Cargo(base.cargo.cable_length, mu, base.cargo.mass)
    )


@dataclass
class _LaneRun:
    """A sea-state-4 lane's history, with the ship's roll and sway at the crane."""

    t: np.ndarray
    theta: np.ndarray
    beta: np.ndarray
    roll: np.ndarray
    sway: np.ndarray


def _significant_swing(run) -> float:
    return significant_amplitude(run.theta[window(run.t, TRANSIENT)])


def _checks(table) -> dict:
    t = np.arange(0.0, 40000.0, 0.5)
    hs = 4 * np.std(realise(SS4).elevation(t))
    j = int(np.argmin(np.abs(table.heading - math.pi / 2)))
    roll = np.abs(table.rao[DOFS.index("roll"), :, j])
    data, hydro = s175(0.0), s175_hydrodynamics(0.0)
    js = int(np.argmin(np.abs(data.heading - math.pi / 2)))
    sway = DOFS.index("sway")
    solved = hydro.solve()[sway, :, js]
    err = np.abs(solved - data.rao[sway, :, js]) / np.abs(data.rao[sway, :, js])
    return {
        "hs": hs,
        "roll_period": 2 * math.pi / table.omega[np.argmax(roll)],
        "sway_err": float(np.median(err)),
    }


def run(out="results", horizon: float = HORIZON) -> FigureResult:
    out = output_dir(out)
    table = tacs1_proxy()
    position = params.TACS_CRANE2_POSITION
    crane = _crane(params.REAL_SEA_CARGO_DAMPING)
    law = params.TACS_CONTROL
    checks = _checks(table)

    small = crane_motion(SMALL, table, position)
    small_run = build_crane_diagram(crane, small, law, BoomDrive.IDEAL).simulate(horizon)
    small_linear = significant_swing(small, crane, law)
    small_nonlinear = _significant_swing(small_run)

    motion = crane_motion(SS4, table, position)
    lanes = run_batch(
        [Lane(crane, motion, None), Lane(crane, motion, law)],
        horizon,
        sample_period=law.sample_period,
        history_every=1,
    )
    ship_now = motion.evaluate(lanes.t)
    runs = {
        name: _LaneRun(
            lanes.t,
            lanes.theta[i],
            lanes.beta[i],
            ship_now[DOFS.index("roll"), 0],
            ship_now[DOFS.index("sway"), 0],
        )
        for i, name in enumerate(("uncontrolled", "controlled"))
    }
    swing = {name: _significant_swing(r) for name, r in runs.items()}
    spectral = {
        (mu, ctl): significant_swing_spectral(
            SS4, table, position, _crane(mu), law if ctl else None
        )
        for mu in DAMPINGS
        for ctl in (False, True)
    }
    ship = significant_motion(motion)

    result = FigureResult(
        "seas", "beyond the thesis: T-ACS crane, tacs1_proxy, sea state 4", horizon
    )
    mu0 = params.REAL_SEA_CARGO_DAMPING
    result.rows = [
        Row(
            "hs_recovered_rel_err",
            abs(checks["hs"] / SS4.hs - 1),
            "",
            note="4 std of a 40000 s realisation against Hs 1.88 m",
        ),
        Row(
            "tacs_proxy_roll_period_s",
            checks["roll_period"],
            "s",
            thesis=9.4,
            note="peak of the proxy's beam-sea roll RAO; the IMO estimate for GM 9.42 ft",
        ),
        Row(
            "sway_rao_consistency_median_rel_err",
            checks["sway_err"],
            "",
            note="S175 sway RAO solved from its coefficients against the file's",
        ),
        Row(
            "linear_vs_nonlinear_rel_diff",
            abs(small_nonlinear / small_linear - 1),
            "",
            note="Hs 0.5 m, ideal boom, one realisation: significant swing",
        ),
        Row(
            "ss4_ship_roll_significant_deg",
            math.degrees(ship["roll"]),
            "deg",
            note="at the crane, 2 sigma",
        ),
        Row("ss4_ship_sway_significant_m", ship["sway"], "m", note="at the crane's station"),
        Row("ss4_ship_heave_significant_m", ship["heave"], "m", note="at the crane's station"),
        Row(
            "ss4_significant_swing_uncontrolled_deg",
            math.degrees(swing["uncontrolled"]),
            "deg",
            note=f"nonlinear, one realisation (seed {SS4.seed}), mu = {mu0:g} 1/s",
        ),
        Row(
            "ss4_significant_swing_controlled_deg",
            math.degrees(swing["controlled"]),
            "deg",
            note="the same, k = 0.05, tau = 2.5 s, boom on its PID",
        ),
        Row(
            "ss4_peak_swing_uncontrolled_deg",
            math.degrees(np.max(np.abs(runs["uncontrolled"].theta))),
            "deg",
        ),
        Row(
            "ss4_peak_swing_controlled_deg",
            math.degrees(np.max(np.abs(runs["controlled"].theta))),
            "deg",
        ),
        Row("ss4_boom_pp_controlled_rad", float(np.ptp(runs["controlled"].beta)), "rad"),
    ]
    for mu in DAMPINGS:
        for ctl in (False, True):
            label = "controlled" if ctl else "uncontrolled"
            result.rows.append(
                Row(
                    f"ss4_linear_{label}_mu_{mu:g}_deg",
                    math.degrees(spectral[(mu, ctl)]),
                    "deg",
                    note="linear, from the spectrum (expected value)",
                )
            )

    fig, axes = plt.subplots(3, 1, figsize=(9, 9))
    w = np.linspace(*SS4.frequency_band(), 2000)
    rao = at_point(table.at(w, np.full_like(w, SS4.heading)), (position[0], 0.0, 0.0))
    axes[0].plot(w, np.abs(rao[DOFS.index("sway")]) ** 2 * SS4.density(w), label="sway [m^2 s]")
    axes[0].plot(
        w,
        (crane.boom.nominal_tip_height * np.abs(rao[DOFS.index("roll")])) ** 2 * SS4.density(w),
        label="roll x tip height [m^2 s]",
    )
    axes[0].axvline(crane.cargo.natural_frequency, color="k", ls=":", lw=0.8)
    axes[0].set_xlim(0.3, 1.6)
    axes[0].set_xlabel("encounter frequency [rad/s] (dotted: the pendulum's w0)")
    axes[0].set_title("(a) the ship's motion at the crane: spectra")
    axes[0].legend(loc="upper right")
    axes[0].grid(alpha=0.3)
    t = runs["controlled"].t
    axes[1].plot(t, np.degrees(runs["controlled"].roll), lw=0.7, label="roll [deg]")
    axes[1].plot(t, runs["controlled"].sway, lw=0.7, label="sway [m]")
    axes[1].set_title("(b) the realisation (seed 0)")
    axes[1].legend(loc="upper right")
    for name, r in runs.items():
        axes[2].plot(r.t, np.degrees(r.theta), lw=0.7, label=name)
    axes[2].set_title("(c) the cable angle [deg]")
    axes[2].legend(loc="upper right")
    finish_time_panels(
        fig, axes[1:], "", "Beyond the thesis: T-ACS crane on tacs1_proxy, sea state 4, beam seas"
    )
    fig.tight_layout()
    save_figure(
        fig,
        out,
        "seas_ss4",
        result,
        arrays={
            "t": t,
            "roll": runs["controlled"].roll,
            "sway": runs["controlled"].sway,
            "theta_uncontrolled": runs["uncontrolled"].theta,
            "theta_controlled": runs["controlled"].theta,
            "omega": w,
        },
    )
    return result


main = script_main(run, __doc__)
