"""Fig 4.9: the platform tracking a ship motion: actual against desired leg angles.

Roll 2 deg and pitch 1 deg at 0.5 Hz, heave 0.5 in at 1 Hz (as body rates p, q of eq 3.9 and
the heave), the simulated centre of gravity at the midjoint of leg pair one (section 4.5), no
crane on the platform. The full diagram (``builders.build_platform_diagram``): integrator,
pose, IK, three PD-amplifier-motor-gearhead loops, forward kinematics of the actual legs.
Reports the tracking error per leg, the achieved deck pose against the asked one (normal,
plunge), the heading (twist) error the wrist's symmetry leaves, and the parasitic surge and
sway of eq 3.41. The twist of the thesis's motion is round-off: in-phase roll and pitch rates
of one frequency are a rotation about a fixed horizontal axis, which has none; so the twist is
also reported for the same rates a quarter period apart (a coning motion, whose yaw drifts,
eq 3.24), the motion that shows what the wrist's missing yaw costs. Then then the tracking and pose
errors again with the optional non-idealities of
section 2.4 (encoder resolution, gearhead backlash).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from cranedrake.builders import build_platform_diagram, simulate_euler_angles
from cranedrake.figures._common import FigureResult, Row, output_dir, plt, save_figure, script_main
from cranedrake.params import (
    PLATFORM_BACKLASH,
    PLATFORM_DRIVE,
    PLATFORM_ENCODER,
    PLATFORM_WRIST,
    Harmonic,
    ShipMotion,
)
from cranedrake.physics.carpal_wrist import home_leg_angle, midjoints, twist_error
from cranedrake.physics.rotation import rotation_matrix
from cranedrake.units import deg, inch

HORIZON = 10.0  # s: five roll periods
MOTION = ShipMotion(
    roll=Harmonic(deg(2.0), 0.5), pitch=Harmonic(deg(1.0), 0.5), heave=Harmonic(inch(0.5), 1.0)
)
#: The same rates with the pitch a quarter period behind the roll.
CONING = ShipMotion(
    roll=Harmonic(deg(2.0), 0.5),
    pitch=Harmonic(deg(1.0), 0.5, -np.pi / 2),
    heave=Harmonic(inch(0.5), 1.0),
)


def max_twist(euler_angles) -> float:
    """The largest |heading error| the wrist leaves over a history of [phi, theta, psi]."""
    return max(abs(twist_error(rotation_matrix(*e))) for e in np.asarray(euler_angles).T)


def run(out="results", horizon: float = HORIZON) -> FigureResult:
    out = output_dir(out)
    wrist = PLATFORM_WRIST
    cg = midjoints(np.full(3, home_leg_angle(wrist)), wrist)[0][:2]
    handles = build_platform_diagram(MOTION, wrist, cg_offset=cg)
    logs = handles.simulate(horizon)
    t = logs["t"]
    err = logs["actual_legs"] - logs["desired_legs"]
    per_leg = np.max(np.abs(err), axis=1)
    cosang = np.clip(np.sum(logs["achieved_normal"] * logs["desired_normal"], axis=0), -1, 1)
    normal_err = float(np.max(np.arccos(cosang)))
    plunge_err = float(np.max(np.abs(logs["achieved_plunge"] - logs["desired_plunge"])))
    twist = max_twist(logs["euler_angles"])
    coning = simulate_euler_angles(CONING, horizon, 0.01)
    coning_twist = max_twist(coning.euler)
    # The same with the encoders' 0.09 deg and the gearheads' 0.17 deg backlash (section 2.4).
    real = replace(PLATFORM_DRIVE, encoder_resolution=PLATFORM_ENCODER, backlash=PLATFORM_BACKLASH)
    real_logs = build_platform_diagram(MOTION, wrist, real, cg_offset=cg).simulate(horizon)
    real_err = np.max(np.abs(real_logs["actual_legs"] - real_logs["desired_legs"]))
    real_cos = np.clip(
        np.sum(real_logs["achieved_normal"] * real_logs["desired_normal"], axis=0), -1, 1
    )
    result = FigureResult("fig4_9", "platform tracking: actual vs desired leg angles", horizon)
    result.rows = [
        Row(
            "max_tracking_error_rad",
            float(per_leg.max()),
            "rad",
            note="largest over the three legs",
        )
    ]
    result.rows += [
        Row(f"max_tracking_error_leg{i + 1}_rad", float(e), "rad") for i, e in enumerate(per_leg)
    ]
    result.rows += [
        Row("rms_tracking_error_rad", float(np.sqrt(np.mean(err**2))), "rad"),
        Row("max_deck_normal_error_rad", normal_err, "rad", note="achieved vs asked"),
        Row("max_plunge_error_m", plunge_err, "m", note="achieved vs asked"),
        Row(
            "max_heading_error_rad",
            float(twist),
            "rad",
            note="the wrist's twist vs the 3-2-1 rotation: none for in-phase rates",
        ),
        Row(
            "max_heading_error_coning_rad",
            float(coning_twist),
            "rad",
            note="the same rates, pitch a quarter period behind",
        ),
        Row(
            "final_yaw_coning_rad",
            float(coning.euler[2][-1]),
            "rad",
            note="the coning motion's yaw drift after the horizon",
        ),
        Row("max_parasitic_surge_m", float(np.max(np.abs(logs["parasitic"][0]))), "m"),
        Row("max_parasitic_sway_m", float(np.max(np.abs(logs["parasitic"][1]))), "m"),
        Row("max_amplifier_input_V", float(np.max(np.abs(logs["voltage"]))), "V"),
        Row(
            "max_tracking_error_encoder_backlash_rad",
            float(real_err),
            "rad",
            note="0.09 deg encoders, 0.17 deg backlash",
        ),
        Row(
            "max_deck_normal_error_encoder_backlash_rad", float(np.max(np.arccos(real_cos))), "rad"
        ),
    ]
    fig, axes = plt.subplots(3, 1, figsize=(9, 7), sharex=True)
    for i, ax in enumerate(axes):
        ax.plot(t, np.degrees(logs["desired_legs"][i]), "--", lw=1.0, label="desired")
        ax.plot(t, np.degrees(logs["actual_legs"][i]), lw=1.0, label="actual")
        ax.set_ylabel(f"leg {i + 1} [deg]")
        ax.grid(alpha=0.3)
    axes[0].legend(loc="upper right")
    axes[-1].set_xlabel("time [s]")
    fig.suptitle(
        "Fig 4.9: platform leg angles, roll 2 deg, pitch 1 deg (0.5 Hz), heave 0.5 in (1 Hz)"
    )
    save_figure(fig, out, "fig4_9", result)
    result.files.append(logs.to_npz(out / "fig4_9.npz").name)
    return result


main = script_main(run, __doc__)
