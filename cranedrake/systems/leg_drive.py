"""The platform's drive chain (thesis Fig 4.2, eqs 4.6-4.19): PD, amplifier, DC motor,
gearhead and four-bar, for the three legs at once, from Drake primitives."""

from __future__ import annotations

import numpy as np
from pydrake.systems.controllers import PidController
from pydrake.systems.primitives import Gain, LinearSystem

from cranedrake.params import DcMotor, LegDrive


def motor_matrices(motor: DcMotor, n: int = 1):
    """(A, B, C, D) of n DC motors, eq 4.16 with L = 0 (eq 4.13): state [angles, rates],
    input the armature voltages v_m, output the state.

        I theta'' = (K_m / R) (v_m - K_b theta')
    """
    a = -motor.torque_constant * motor.back_emf_constant / (motor.resistance * motor.inertia)
    b = motor.torque_constant / (motor.resistance * motor.inertia)
    eye, zero = np.eye(n), np.zeros((n, n))
    A = np.block([[zero, eye], [zero, a * eye]])
    B = np.vstack([zero, b * eye])
    return A, B, np.eye(2 * n), np.zeros((2 * n, n))


def make_motors(motor: DcMotor, n: int = 3) -> LinearSystem:
    """n independent motors as one Drake ``LinearSystem`` (the armature inductance, 4.6 mH
    for the Baldor, is neglected as in eq 4.13: its electrical pole R/L = 261 rad/s sits
    4.5 times beyond the closed loop's 58 rad/s; ``figures.root_locus`` shows what keeping it
    changes)."""
    return LinearSystem(*motor_matrices(motor, n))


def make_leg_pd(drive: LegDrive, n: int = 3) -> PidController:
    """The PD of eq 4.6 on the motor angle, Kp e + Kd e' (Drake's ``PidController`` with
    ki = 0; its integrator state is then unused)."""
    return PidController(kp=np.full(n, drive.kp), ki=np.zeros(n), kd=np.full(n, drive.kd))


def make_amplifier(drive: LegDrive, n: int = 3) -> Gain:
    """Eq 4.8: v_m = K_a v_a."""
    return Gain(drive.amplifier_gain, n)


def closed_loop_polynomial(drive: LegDrive):
    """Coefficients of the closed loop's characteristic polynomial (eq 4.20's denominator),
    R I s^2 + (K_m K_b + K_D K_a K_m) s + K_D K_a K_m a, highest power first."""
    m = drive.motor
    a = drive.kp / drive.kd if drive.kd > 0 else np.inf
    kd_loop = drive.kd * drive.amplifier_gain * m.torque_constant
    return np.array(
        [m.resistance * m.inertia, m.torque_constant * m.back_emf_constant + kd_loop, kd_loop * a]
    )
