"""The boom's luff-angle servo: Drake's ``PidController`` (thesis section 5.5, Fig 5.5b)."""

from __future__ import annotations

import numpy as np
from pydrake.systems.controllers import PidController

from cranedrake.params import PidGains


def make_boom_pid(gains: PidGains) -> PidController:
    """PID on the boom angle: torque = kp (beta_r - beta) + ki int(beta_r - beta) + kd (beta_r' -
    beta').

    Input ports ``estimated_state`` [beta, beta'] and ``desired_state`` [beta_r, beta_r'];
    output ``control`` [tau]. The reference rate beta_r' comes from the law, so the
    derivative term does not drag the boom behind a moving reference.

    The presets choose the gains by ``PidGains.triple_pole``: all three closed-loop poles of
    I s^3 + kd s^2 + kp s + ki at -5 w0, I the inertia the luff torque sees with the cargo
    hanging free (``Crane.effective_boom_inertia``). The tracking error transfer function of
    that loop is s^3 / (s + p)^3, 0.8 % at the pendulum's frequency, so the servoed boom is
    close to the ideal boom the thesis's linear analysis assumes, while the poles stay slow
    enough for a luffing drive. The integral term carries the boom's static load; the
    diagram builder starts it at the holding torque, so the run begins in equilibrium.
    """
    return PidController(kp=np.array([gains.kp]), ki=np.array([gains.ki]), kd=np.array([gains.kd]))
