"""Fig 3.2: the perturbation solutions of the Euler-angle kinematics against the integrated
eq 3.8, for W1 = W2 = 0.5 Hz and for W1 = 2 W2 = 1 Hz, A1 = 5 deg, A2 = 2.5 deg.

The integration runs through the ``EulerRateIntegrator`` LeafSystem (Drake RK5, accuracy
1e-12); the analytic curves are ``euler_perturbation.euler_angles_perturbation`` (eq 3.31 with
its corrected coefficients, eq 3.33).
"""

from __future__ import annotations

import numpy as np

from cranedrake.builders import simulate_euler_angles
from cranedrake.figures._common import FigureResult, Row, output_dir, plt, save_figure, script_main
from cranedrake.params import Harmonic, ShipMotion
from cranedrake.physics.euler_perturbation import euler_angles_perturbation
from cranedrake.units import deg

HORIZON = 10.0  # s
A1, A2 = deg(5.0), deg(2.5)
CASES = {"equal": (0.5, 0.5), "double": (1.0, 0.5)}  # (W1, W2) in Hz


def integrate_body_rates(a1, f1, a2, f2, horizon, log_period=0.005):
    """Eq 3.8 for p = a1 W1 cos(W1 t), q = a2 W2 cos(W2 t), r = 0, through the LeafSystem.

    The rates are the roll and pitch rates of a ship motion with roll a1 sin(W1 t) and pitch
    a2 sin(W2 t) (``builders.simulate_euler_angles``); returns (t, [phi, theta, psi])."""
    run = simulate_euler_angles(
        ShipMotion(roll=Harmonic(a1, f1), pitch=Harmonic(a2, f2)), horizon, log_period
    )
    return run.t, run.euler


def run(out="results", horizon: float = HORIZON) -> FigureResult:
    out = output_dir(out)
    result = FigureResult("fig3_2", "Euler angles: perturbation solution vs integration", horizon)
    fig, axes = plt.subplots(3, 2, figsize=(10, 7), sharex=True)
    worst = 0.0
    arrays = {}
    for col, (case, (f1, f2)) in enumerate(CASES.items()):
        t, numeric = integrate_body_rates(A1, f1, A2, f2, horizon)
        analytic = np.array(euler_angles_perturbation(t, A1, 2 * np.pi * f1, A2, 2 * np.pi * f2))
        errors = np.max(np.abs(numeric - analytic), axis=1)
        arrays.update(
            {f"{case}.t": t, f"{case}.integrated": numeric, f"{case}.perturbation": analytic}
        )
        for row, (name, err) in enumerate(zip(("phi", "theta", "psi"), errors)):
            ax = axes[row, col]
            ax.plot(t, np.degrees(numeric[row]), lw=1.0, label="integrated eq 3.8")
            ax.plot(t, np.degrees(analytic[row]), "--", lw=1.0, label="perturbation")
            ax.set_ylabel(f"{name} [deg]")
            ax.grid(alpha=0.3)
            result.rows.append(Row(f"max_error_{name}_{case}_rad", float(err), "rad"))
        worst = max(worst, float(errors.max()))
        axes[0, col].set_title(f"W1 = {f1} Hz, W2 = {f2} Hz")
    axes[0, 0].legend(loc="upper right", fontsize=8)
    for ax in axes[-1]:
        ax.set_xlabel("time [s]")
    result.rows.insert(
        0,
        Row(
            "max_error_rad",
            worst,
            "rad",
            note="largest |perturbation - integrated| over both cases",
        ),
    )
    fig.suptitle("Fig 3.2: Euler angles for sinusoidal roll and pitch rates (A1 = 5, A2 = 2.5 deg)")
    save_figure(fig, out, "fig3_2", result, arrays)
    return result


main = script_main(run, __doc__)
