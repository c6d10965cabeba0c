"""Benchmark: the 600 s controlled T-ACS run (Fig 6.5) through the Drake diagram, against a
plain numpy RK4 loop with a history buffer computing the same equations, in the same process.

    python analysis/benchmark_simulation.py [--horizon 600] [--repeats 3]

The plain loop steps the boom-cargo state, the PID integrator and the delay line exactly as the
diagram does: RK4 with step h (the delay's sample period), the cable signal sampled every h
into a ring buffer, the law evaluated on the sample taken N = tau / h periods earlier and held
for one period. It calls the same scalar functions as the LeafSystems (the physics is checked
elsewhere, against MultibodyPlant); what differs is the framework: Drake's diagram, ports,
caching and error-controlled RK3 against a bare loop. Prints both wall times, their ratio and
the largest difference between the two cable-angle histories. Not a test: no timing is
asserted anywhere.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from cranedrake import params
from cranedrake.diagrams import BoomDrive, build_crane_diagram
from cranedrake.kinematics import luff_for_tip_x
from cranedrake.systems import boom_cargo_accelerations, holding_torque


def plain_rk4(crane: params.Crane, motion: params.ShipMotion, law: params.DelayedFeedback,
              horizon: float) -> tuple[np.ndarray, np.ndarray]:
    """The controlled crane by fixed-step RK4 with a ring buffer for the delay line."""
    h, n_delay = law.sample_period, law.delay_steps
    b, kl = crane.boom, law.gain * crane.cargo.cable_length
    x0 = b.nominal_tip_x
    kp, ki, kd = crane.pid.kp, crane.pid.ki, crane.pid.kd
    roll_h, heave_h = motion.roll, motion.heave

    def ship(t):
        out = []
        for hm in (roll_h, heave_h):
            arg = hm.omega * t + hm.phase
            s, c = np.sin(arg), np.cos(arg)
            out.append((hm.amplitude * s, hm.amplitude * hm.omega * c,
                        -hm.amplitude * hm.omega**2 * s))
        return out

    def reference(delayed, roll):
        th, thd, thdd = delayed
        s, c = np.sin(th), np.cos(th)
        return luff_for_tip_x((x0 + kl * s, kl * c * thd, kl * (c * thdd - s * thd * thd)), roll,
                              b.pivot_distance, b.pivot_angle, b.length)

    def f(t, x, delayed):
        roll, heave = ship(t)
        beta_r, beta_r_dot, _ = reference(delayed, roll)
        torque = kp * (beta_r - x[0]) + ki * x[4] + kd * (beta_r_dot - x[2])
        bdd, tdd = boom_cargo_accelerations(x[0:2], x[2:4], roll, heave, torque, crane)
        return np.array([x[2], x[3], bdd, tdd, beta_r - x[0]]), tdd

    steps = int(round(horizon / h))
    # History theta = 0 for t < 0 (theta0 = 0 here), as the diagram's initial context.
    ring = np.zeros((n_delay + 1, 3))
    roll0, _ = ship(0.0)
    beta0, beta0_dot, _ = reference((0.0, 0.0, 0.0), roll0)
    x = np.array([beta0, 0.0, beta0_dot, 0.0, holding_torque(beta0, 0.0, crane) / ki])
    theta = np.empty(steps + 1)
    theta[0] = x[1]
    for k in range(steps):
        t = k * h
        # Drake's DiscreteTimeDelay update at t_k: sample the cable signal (theta'' with the
        # output held since t_{k-1}, which sits in the slot about to be overwritten), then
        # release the sample of t_{k-N}. Slots never written hold the zero history.
        slot = k % (n_delay + 1)
        _, tdd_now = f(t, x, ring[slot])
        ring[slot] = (x[1], x[3], tdd_now)
        delayed = ring[(k - n_delay) % (n_delay + 1)]
        k1, _ = f(t, x, delayed)
        k2, _ = f(t + h / 2, x + h / 2 * k1, delayed)
        k3, _ = f(t + h / 2, x + h / 2 * k2, delayed)
        k4, _ = f(t + h, x + h * k3, delayed)
        x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        theta[k + 1] = x[1]
    return np.arange(steps + 1) * h, theta


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument("--horizon", type=float, default=600.0, help="simulated seconds")
    parser.add_argument("--repeats", type=int, default=3, help="best of this many runs")
    args = parser.parse_args(argv)
    crane = params.tacs1()
    motion = params.tacs1_resonant_motion(crane)
    law = params.TACS_CONTROL

    def best(fn):
        times, out = [], None
        for _ in range(args.repeats):
            start = time.perf_counter()
            out = fn()
            times.append(time.perf_counter() - start)
        return min(times), out

    handles = build_crane_diagram(crane, motion, law, BoomDrive.PID)
    t_drake, run = best(lambda: handles.simulate(args.horizon))
    t_plain, (t_p, theta_p) = best(lambda: plain_rk4(crane, motion, law, args.horizon))
    theta_d = np.interp(t_p, run.t, run.theta)
    diff = np.max(np.abs(theta_d - theta_p))
    print(f"controlled T-ACS, {args.horizon:g} s simulated, best of {args.repeats}")
    print(f"  Drake diagram (RK3, accuracy 1e-7): {t_drake:8.3f} s wall, "
          f"{run.steps} steps")
    print(f"  plain numpy RK4 + ring buffer:      {t_plain:8.3f} s wall, "
          f"{len(t_p) - 1} steps")
    print(f"  ratio Drake / plain:                {t_drake / t_plain:8.2f}")
    print(f"  largest |theta_drake - theta_plain|: {diff:.3g} rad "
          f"(peak theta {np.max(np.abs(theta_p)):.3g} rad)")


if __name__ == "__main__":
    main()
