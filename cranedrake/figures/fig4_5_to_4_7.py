"""Figs 4.5-4.7: root loci of one platform axis under PD control, and its step response.

Plant and PD of eqs 4.6-4.19 (Baldor motor, K_a = 9, I = 16.43e-4 kg m^2, L = 0 as eq 4.13);
the closed loop's characteristic polynomial R I s^2 + (K_m K_b + K_D K_a K_m) s + K_D K_a K_m a
traced over K_D for a = 1000, 500, 250 (Fig 4.5) and a = 800 (Fig 4.6, the chosen
K_D = 0.00244, K_P = 1.95). The chosen poles are checked against Drake: the single-axis loop
(PidController, Gain, LinearSystem) linearized by ``Linearize``. Fig 4.7: the step response of
eq 4.20 (PD on the error, whose zero at -a shows in the response), and of the Drake loop with
the PD's derivative on the measured rate (no reference rate for a step). Also reported: the
poles with the armature inductance L = 4.6 mH kept.
"""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, Linearize, LogVectorOutput
from scipy import signal

from cranedrake.builders import run_simulation, simulator_config
from cranedrake.figures._common import (
    FigureResult,
    Row,
    output_dir,
    plt,
    save_arrays,
    save_figure,
    script_main,
)
from cranedrake.params import PLATFORM_DRIVE, LegDrive
from cranedrake.systems import closed_loop_polynomial, make_amplifier, make_leg_pd, make_motors


def single_axis_loop(drive: LegDrive, step: float | None = None):
    """One axis in Drake: PD -> amplifier -> motor, feedback of the motor state. With
    ``step`` the desired state is the constant [step, 0]; otherwise it is an input port."""
    builder = DiagramBuilder()
    pd = builder.AddNamedSystem("pd", make_leg_pd(drive, 1))
    amp = builder.AddNamedSystem("amplifier", make_amplifier(drive, 1))
    motor = builder.AddNamedSystem("motor", make_motors(drive.motor, 1))
    builder.Connect(pd.get_output_port_control(), amp.get_input_port())
    builder.Connect(amp.get_output_port(), motor.get_input_port())
    builder.Connect(motor.get_output_port(), pd.get_input_port_estimated_state())
    if step is None:
        builder.ExportInput(pd.get_input_port_desired_state(), "desired_state")
    else:
        src = builder.AddSystem(ConstantVectorSource(np.array([step, 0.0])))
        builder.Connect(src.get_output_port(), pd.get_input_port_desired_state())
    log = LogVectorOutput(motor.get_output_port(), builder, 1e-4)
    builder.ExportOutput(motor.get_output_port(), "motor_state")
    return builder.Build(), log


def drake_closed_loop_poles(drive: LegDrive) -> np.ndarray:
    """Eigenvalues of the linearized single-axis loop, less the PID's unused integrator."""
    diagram, _ = single_axis_loop(drive)
    context = diagram.CreateDefaultContext()
    diagram.get_input_port().FixValue(context, [0.0, 0.0])
    eig = np.linalg.eigvals(Linearize(diagram, context).A())
    return np.sort_complex(eig[np.abs(eig) > 1e-9])


def step_metrics(t, y, final: float = 1.0) -> dict:
    """Rise time (10-90 %), overshoot [%] and 2 % settling time of a step response."""
    y = np.asarray(y) / final
    t10 = t[np.argmax(y >= 0.1)]
    t90 = t[np.argmax(y >= 0.9)]
    outside = np.nonzero(np.abs(y - 1.0) > 0.02)[0]
    settle = t[outside[-1] + 1] if outside.size and outside[-1] + 1 < t.size else t[0]
    return {
        "rise_s": float(t90 - t10),
        "overshoot_pct": float(100 * max(0.0, y.max() - 1.0)),
        "settling_s": float(settle),
    }


def damping_ratio(poles) -> float:
    """zeta of the complex pair (the least damped pole)."""
    poles = np.asarray(poles)
    return float(np.min(-poles.real / np.abs(poles)))


def run(out="results") -> list[FigureResult]:
    out = output_dir(out)
    drive = PLATFORM_DRIVE
    m = drive.motor
    kd_values = np.geomspace(1e-6, 0.1, 600)

    def locus(a):
        return np.array(
            [np.roots(closed_loop_polynomial(LegDrive(kp=a * kd, kd=kd))) for kd in kd_values]
        )

    # Fig 4.5
    r45 = FigureResult("fig4_5", "root loci for a = 1000, 500, 250", None)
    fig, axes = plt.subplots(1, 3, figsize=(13, 4))
    loci = {"kd": kd_values}
    for ax, a in zip(axes, (1000.0, 500.0, 250.0)):
        roots = locus(a)
        loci[f"poles_a{a:g}"] = roots
        ax.plot(roots.real, roots.imag, "k.", ms=1)
        ol = np.roots([m.resistance * m.inertia, m.torque_constant * m.back_emf_constant, 0])
        ax.plot(ol.real, ol.imag, "x", ms=8)
        ax.plot([-a], [0], "o", mfc="none", ms=8)
        ax.set_title(f"a = {a:g}")
        ax.set_xlabel("Re s [1/s]")
        ax.grid(alpha=0.3)
        ax.set_xlim(-1.5 * a, 50)
        zeta_max = np.nanmin(np.where(np.abs(roots.imag) > 0, -roots.real / np.abs(roots), np.nan))
        r45.rows.append(
            Row(
                f"least_damping_ratio_a{a:g}",
                float(zeta_max),
                "",
                note="smallest zeta along the locus",
            )
        )
    axes[0].set_ylabel("Im s [rad/s]")
    fig.suptitle("Fig 4.5: root loci of one platform axis under PD control (x poles, o zero)")
    save_figure(fig, out, "fig4_5", r45)
    save_arrays(out, "fig4_5", r45, dict(**loci))

    # Fig 4.6
    a = drive.kp / drive.kd
    chosen = np.roots(closed_loop_polynomial(drive))
    drake_poles = drake_closed_loop_poles(drive)
    with_l = np.roots(
        [
            m.inductance * m.inertia,
            m.resistance * m.inertia,
            m.torque_constant * m.back_emf_constant
            + drive.kd * drive.amplifier_gain * m.torque_constant,
            drive.kp * drive.amplifier_gain * m.torque_constant,
        ]
    )
    pair_l = with_l[np.abs(with_l.imag) > 0]
    r46 = FigureResult("fig4_6", f"root locus for a = {a:g}, K_D = {drive.kd}", None)
    r46.rows = [
        Row(
            "damping_ratio",
            damping_ratio(chosen),
            "",
            thesis=0.707,
            note="poles 'approximately +-45 deg'",
        ),
        Row(
            "pole_angle_deg",
            float(np.degrees(np.arccos(damping_ratio(chosen)))),
            "deg",
            thesis=45.0,
        ),
        Row("natural_frequency_rad_s", float(np.abs(chosen[0])), "rad/s"),
        Row(
            "drake_pole_mismatch",
            float(np.max(np.abs(np.sort_complex(chosen) - drake_poles))),
            "1/s",
            note="Drake Linearize vs the polynomial",
        ),
        Row(
            "damping_ratio_with_inductance",
            damping_ratio(pair_l),
            "",
            note=f"L = 4.6 mH kept: third pole at "
            f"{with_l[np.abs(with_l.imag) == 0][0].real:.0f} 1/s",
        ),
    ]
    fig, ax = plt.subplots(figsize=(6.5, 5))
    roots = locus(a)
    ax.plot(roots.real, roots.imag, "k.", ms=1)
    ax.plot(chosen.real, chosen.imag, "s", ms=8, label=f"K_D = {drive.kd}")
    ax.plot(drake_poles.real, drake_poles.imag, "+", ms=12, label="Drake Linearize")
    ax.plot([-a], [0], "o", mfc="none", ms=8)
    lim = 1.3 * np.abs(chosen[0])
    ax.plot([0, -lim], [0, lim], "k:", lw=0.6)
    ax.plot([0, -lim], [0, -lim], "k:", lw=0.6)
    ax.set_xlim(-2 * lim, 20)
    ax.set_ylim(-1.2 * lim, 1.2 * lim)
    ax.set_xlabel("Re s [1/s]")
    ax.set_ylabel("Im s [rad/s]")
    ax.grid(alpha=0.3)
    ax.legend()
    ax.set_title(f"Fig 4.6: root locus, a = {a:g} (dotted: +-45 deg)")
    save_figure(fig, out, "fig4_6", r46)
    save_arrays(
        out,
        "fig4_6",
        r46,
        dict(kd=kd_values, poles=roots, chosen=chosen, drake=drake_poles, with_inductance=with_l),
    )

    # Fig 4.7
    kl = drive.kd * drive.amplifier_gain * m.torque_constant
    tf = signal.TransferFunction([kl, kl * a], closed_loop_polynomial(drive))
    t = np.linspace(0, 0.25, 5001)
    t, y = signal.step(tf, T=t)
    thesis_step = step_metrics(t, y)
    diagram, log = single_axis_loop(drive, step=1.0)
    sim = run_simulation(
        diagram, diagram.CreateDefaultContext(), 0.25, simulator_config("runge_kutta3", 0.1, 1e-9)
    )
    data = log.FindLog(sim.get_context())
    drake_step = step_metrics(data.sample_times(), data.data()[0])
    r47 = FigureResult("fig4_7", "closed-loop step response, K_P = 1.95, K_D = 0.00244", 0.25)
    r47.rows = [
        Row("overshoot_pct", thesis_step["overshoot_pct"], "%", note="eq 4.20"),
        Row("rise_time_s", thesis_step["rise_s"], "s", note="10-90 %, eq 4.20"),
        Row("settling_time_s", thesis_step["settling_s"], "s", note="2 %, eq 4.20"),
        Row(
            "drake_overshoot_pct",
            drake_step["overshoot_pct"],
            "%",
            note="Drake loop, derivative on the measured rate",
        ),
        Row("drake_rise_time_s", drake_step["rise_s"], "s"),
        Row("drake_settling_time_s", drake_step["settling_s"], "s"),
    ]
    fig, ax = plt.subplots(figsize=(6.5, 4))
    ax.plot(t * 1e3, y, label="eq 4.20 (PD on the error)")
    ax.plot(
        data.sample_times() * 1e3,
        data.data()[0],
        "--",
        label="Drake loop (derivative on the measurement)",
    )
    ax.set_xlabel("time [ms]")
    ax.set_ylabel("motor angle / step")
    ax.grid(alpha=0.3)
    ax.legend()
    ax.set_title("Fig 4.7: step response, K_P = 1.95, K_D = 0.00244")
    save_figure(fig, out, "fig4_7", r47)
    save_arrays(
        out, "fig4_7", r47, dict(t=t, eq_4_20=y, drake_t=data.sample_times(), drake=data.data()[0])
    )
    return [r45, r46, r47]


main = script_main(run, __doc__)
