"""The hoisted cargo as a planar pendulum hanging from a moving boom tip (thesis eq 5.3)."""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from cranedrake._scalar import SCALARS
from cranedrake.params import Cargo
from cranedrake.physics.kinematics import cargo_position


def cargo_angular_acceleration(theta, theta_dot, tip_velocity, tip_acceleration, l, mu, g):
    """theta_ddot from eq 5.3, the full nonlinear cable-angle equation.

        theta'' + 2 mu [theta' + xi' cos(theta) + eta' sin(theta)] + (g/l) sin(theta)
                + xi'' cos(theta) + eta'' sin(theta) = 0,

    with xi = x_p / l, eta = y_p / l the boom-tip coordinates scaled by the cable length and
    theta measured from the downward vertical, positive toward +x; l, mu, g: the cargo's cable
    length, damping and gravity (plain values, so that it also runs compiled).
    """
    c, s = np.cos(theta), np.sin(theta)
    vx, vy = tip_velocity
    ax, ay = tip_acceleration
    return -2.0 * mu * (theta_dot + (vx * c + vy * s) / l) - (g / l) * s - (ax * c + ay * s) / l


class CargoState:
    """The state [theta, theta'] of a cargo pendulum (the LeafSystem and its compiled twin,
    ``systems.compiled.CompiledCargoPendulum``)."""

    def state_context(self, context):
        """The context that holds the state: the system's own (a compiled twin's is inside)."""
        return context

    def cable_angle(self, context):
        """theta from the state alone (the ``cable`` port would evaluate the dynamics)."""
        return self.state_context(context).get_continuous_state_vector()[0]

    def set_cable_state(self, context, theta, theta_dot=0.0):
        """Set the initial cable angle [rad] and rate [rad/s] in this system's context."""
        self.state_context(context).get_mutable_continuous_state_vector().SetFromVector(
            np.array([theta, theta_dot])
        )


@TemplateSystem.define("CargoPendulum_", T_list=SCALARS)
def CargoPendulum_(T):
    class Impl(CargoState, LeafSystem_[T]):
        """Eq 5.3 with the boom-tip motion as an input.

        Input port ``tip``: [x_p, y_p, x_p', y_p', x_p'', y_p''] in the inertial frame [m, m/s,
        m/s^2]. State: [theta, theta'] (named ``theta``, ``theta_dot``).
        Output ports: ``cable`` [theta, theta', theta''] (theta'' feeds through from the tip
        acceleration), ``cargo_position`` [x_G, y_G] (eq 5.1).
        """

        def _construct(self, cargo: Cargo, converter=None):
            LeafSystem_[T].__init__(self, converter)
            if not isinstance(cargo, Cargo):
                raise TypeError(f"cargo must be a Cargo; got {type(cargo).__name__}")
            self.cargo = cargo
            self.DeclareContinuousState(1, 1, 0)
            self.tip_input = self.DeclareVectorInputPort("tip", 6)
            self.cable_output = self.DeclareVectorOutputPort("cable", 3, self.CalcCable)
            self.cargo_position_output = self.DeclareVectorOutputPort(
                "cargo_position", 2, self.CalcCargoPosition
            )

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other.cargo, converter=converter)

        def _theta_ddot(self, context, x):
            tip = self.tip_input.Eval(context)
            c = self.cargo
            return cargo_angular_acceleration(
                x[0], x[1], tip[2:4], tip[4:6], c.cable_length, c.damping, c.gravity
            )

        def DoCalcTimeDerivatives(self, context, derivatives):
            x = context.get_continuous_state_vector().CopyToVector()
            derivatives.get_mutable_vector().SetFromVector(
                np.array([x[1], self._theta_ddot(context, x)])
            )

        def CalcCable(self, context, output):
            x = context.get_continuous_state_vector().CopyToVector()
            # theta'' from Drake's cached time derivatives.
            output.SetFromVector(
                np.array([x[0], x[1], self.EvalTimeDerivatives(context).CopyToVector()[1]])
            )

        def CalcCargoPosition(self, context, output):
            x = context.get_continuous_state_vector().CopyToVector()
            tip = self.tip_input.Eval(context)
            output.SetFromVector(
                np.array(cargo_position(tip[0], tip[1], x[0], self.cargo.cable_length))
            )

    return Impl


CargoPendulum = CargoPendulum_[None]
