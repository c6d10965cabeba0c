"""A plain fixed-step loop of the controlled crane: the same sampled loop as the Drake diagram
(``builders.build_crane_diagram`` with ``BoomDrive.PID``), stepped without Drake.

It is the independent check of the diagram's wiring (the tests compare the two runs) and the
baseline of ``analysis/benchmark_simulation.py``. It calls the same scalar functions as the
LeafSystems (physics written once; the physics itself is checked against MultibodyPlant);
what it does itself is the stepping: RK4 with step h (the delay's sample period), the cable
signal sampled every h into a ring buffer, the law evaluated on the sample taken N = tau / h
periods earlier and held for one period, the PID's integrator as a fifth state, the start as
the diagram's ``initial_context`` (history theta0, boom on its reference, the integrator at the
holding torque). The batch engine (issue 13) will compile loops like this one over many lanes.
"""

from __future__ import annotations

import numpy as np

from .kinematics import UnreachableTipTarget, feedback_boom_reference
from .params import Crane, DelayedFeedback, ShipMotion
from .systems import boom_cargo_accelerations, harmonic_motion, holding_torque


def controlled_crane_rk4(crane: Crane, motion: ShipMotion, law: DelayedFeedback, horizon: float,
                         theta0: float = 0.0):
    """The controlled crane by fixed-step RK4; returns (t, theta, beta) at the sample times."""
    h, n_delay = law.sample_period, law.delay_steps
    b, kl = crane.boom, law.gain * crane.cargo.cable_length
    x0 = b.nominal_tip_x
    kp, ki, kd = crane.pid.kp, crane.pid.ki, crane.pid.kd
    dofs = (motion.roll, motion.heave, motion.sway)
    numbers = crane.numbers

    def ship(t):
        return [harmonic_motion(m.amplitude, m.omega, m.phase, t) for m in dofs]

    def reference(delayed, roll):
        return feedback_boom_reference(delayed, roll, x0, kl, b.pivot_distance, b.pivot_angle,
                                       b.length)

    def f(t, x, delayed):
        roll, heave, sway = ship(t)
        beta_r, beta_r_dot, _ = reference(delayed, roll)
        torque = kp * (beta_r - x[0]) + ki * x[4] + kd * (beta_r_dot - x[2])
        bdd, tdd = boom_cargo_accelerations(x[0:2], x[2:4], roll, heave, torque, numbers, sway)
        return np.array([x[2], x[3], bdd, tdd, beta_r - x[0]]), tdd

    steps = int(round(horizon / h))
    ring = np.tile([theta0, 0.0, 0.0], (n_delay + 1, 1))
    roll0 = ship(0.0)[0]
    beta0, beta0_dot, _ = reference((theta0, 0.0, 0.0), roll0)
    x = np.array([beta0, theta0, beta0_dot, 0.0, holding_torque(beta0, theta0, crane) / ki])
    theta, beta = np.empty(steps + 1), np.empty(steps + 1)
    theta[0], beta[0] = x[1], x[0]
    for k in range(steps):
        t = k * h
        # Drake's DiscreteTimeDelay update at t_k: sample the cable signal (theta'' with the
        # output held since t_{k-1}, which sits in the slot about to be overwritten), then
        # release the sample of t_{k-N}.
        slot = k % (n_delay + 1)
        _, tdd_now = f(t, x, ring[slot])
        ring[slot] = (x[1], x[3], tdd_now)
        delayed = ring[(k - n_delay) % (n_delay + 1)]
        k1, _ = f(t, x, delayed)
        k2, _ = f(t + h / 2, x + h / 2 * k1, delayed)
        k3, _ = f(t + h / 2, x + h / 2 * k2, delayed)
        k4, _ = f(t + h, x + h * k3, delayed)
        x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        theta[k + 1], beta[k + 1] = x[1], x[0]
    if not np.all(np.isfinite(theta)):  # luff_for_tip_x gave NaN: a target out of reach
        raise UnreachableTipTarget(f"the law asked for a tip position beyond the boom's reach "
                                   f"at t = {np.argmin(np.isfinite(theta)) * h:.3f} s")
    return np.arange(steps + 1) * h, theta, beta
