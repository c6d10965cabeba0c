"""The platform's achieved deck motion as the planar ship motion a deck-mounted crane sees."""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import LeafSystem

from cranedrake.params import Boom, CarpalWrist, DcMotor
from cranedrake.physics.carpal_wrist import forward_kinematics_midplane


def leg_states(motor_state, voltage, motor: DcMotor, reduction: float):
    """Leg angles, rates and accelerations [a(3), a'(3), a''(3)] from the three motors' state
    [theta_m(3), omega_m(3)] and armature voltages (eq 4.16 with L = 0, over the reduction)."""
    x = np.asarray(motor_state, float)
    a = -motor.torque_constant * motor.back_emf_constant / (motor.resistance * motor.inertia)
    b = motor.torque_constant / (motor.resistance * motor.inertia)
    accel = a * x[3:6] + b * np.asarray(voltage, float)
    return np.concatenate([x[0:3], x[3:6], accel]) / reduction


class PlatformDeckMotion(LeafSystem):
    """Roll, heave and sway (each [value, rate, acceleration]) of a crane on the platform deck.

    The crane's plane is the base frame's y-z plane (boom outboard along +y, perpendicular to
    the roll axis b1); its origin is the rest position of the simulated centre of gravity G,
    on the wrist's axis in the initial midplane. The boom pivot sits at (d cos phi, d sin phi)
    from G at rest, fixed to the deck. From the legs' angles, rates and accelerations the
    deck's pose comes from the forward kinematics (``carpal_wrist.forward_kinematics_midplane``)
    and its rates by differencing it along the legs' Taylor path a +- a' h + a'' h^2 / 2:

        roll  alpha = atan2(d2 . b3, d2 . b2)              (the deck's y axis in the plane)
        sway  = X_pivot - d cos(phi + alpha),   heave = Y_pivot - d sin(phi + alpha),

    so that ``kinematics.pivot_motion`` puts the pivot exactly where the platform does, its
    parasitic translation included. Sampled every ``period`` (the platform's control period)
    and held: a float-only measurement chain, outside any linearized loop.

    Input ``legs`` [a, a', a''] (9); outputs ``roll``, ``heave``, ``sway`` (3 each).
    """

    def __init__(self, wrist: CarpalWrist, boom: Boom, period: float = 1e-3, step: float = 1e-3):
        super().__init__()
        self.wrist, self.boom, self.step = wrist, boom, step
        p0 = wrist.home_plunge
        d, phi = boom.pivot_distance, boom.pivot_angle
        # Pivot in the deck frame (deck origin at (0, 0, 2 p0) at rest).
        self._pivot_deck = np.array([0.0, d * np.cos(phi), d * np.sin(phi) - p0])
        self.legs_input = self.DeclareVectorInputPort("legs", 9)
        self.DeclareDiscreteState(9)
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self.Sample)
        xd = {self.xd_ticket()}
        self.roll_output = self.DeclareVectorOutputPort(
            "roll",
            3,
            lambda c, o: o.SetFromVector(c.get_discrete_state_vector().value()[0:3]),
            prerequisites_of_calc=xd,
        )
        self.heave_output = self.DeclareVectorOutputPort(
            "heave",
            3,
            lambda c, o: o.SetFromVector(c.get_discrete_state_vector().value()[3:6]),
            prerequisites_of_calc=xd,
        )
        self.sway_output = self.DeclareVectorOutputPort(
            "sway",
            3,
            lambda c, o: o.SetFromVector(c.get_discrete_state_vector().value()[6:9]),
            prerequisites_of_calc=xd,
        )

    def planar_pose(self, legs) -> np.ndarray:
        """(alpha, heave, sway) of the deck for leg angles."""
        pose = forward_kinematics_midplane(legs, self.wrist)
        pivot = pose.origin + pose.rotation @ self._pivot_deck
        d2 = pose.rotation[:, 1]
        alpha = np.arctan2(d2[2], d2[1])
        d, phi = self.boom.pivot_distance, self.boom.pivot_angle
        x, y = pivot[1], pivot[2] - self.wrist.home_plunge
        return np.array([alpha, y - d * np.sin(phi + alpha), x - d * np.cos(phi + alpha)])

    def deck_motion(self, legs9) -> np.ndarray:
        """[alpha, alpha', alpha'', h, h', h'', s, s', s''] from [a, a', a'']."""
        a, ad, add = legs9[0:3], legs9[3:6], legs9[6:9]
        h = self.step
        mid = self.planar_pose(a)
        fwd = self.planar_pose(a + ad * h + 0.5 * add * h * h)
        bwd = self.planar_pose(a - ad * h + 0.5 * add * h * h)
        rate = (fwd - bwd) / (2 * h)
        accel = (fwd - 2 * mid + bwd) / (h * h)
        return np.column_stack([mid, rate, accel]).ravel()

    def Sample(self, context, discrete_state):
        discrete_state.get_mutable_vector().SetFromVector(
            self.deck_motion(self.legs_input.Eval(context))
        )


class LegStates(LeafSystem):
    """[a, a', a''] of the three legs from the motors' state and voltages (``leg_states``).

    Inputs ``motor_state`` (6), ``voltage`` (3, at the motors); output ``legs`` (9).
    """

    def __init__(self, motor: DcMotor, reduction: float):
        super().__init__()
        self.motor, self.reduction = motor, reduction
        self.motor_state_input = self.DeclareVectorInputPort("motor_state", 6)
        self.voltage_input = self.DeclareVectorInputPort("voltage", 3)
        self.legs_output = self.DeclareVectorOutputPort(
            "legs",
            9,
            lambda c, o: o.SetFromVector(
                leg_states(
                    self.motor_state_input.Eval(c),
                    self.voltage_input.Eval(c),
                    self.motor,
                    self.reduction,
                )
            ),
        )
