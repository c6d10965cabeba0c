"""The boom's luff with the in-plane swing law in a landing's loop (issue 28): the thesis's
delayed cable-angle feedback (eqs 5.4, 5.14) on the rope's angle, driving the luff through a
rate-limited speed loop, and the boom tip it moves (``physics.landing``: ``rope_angle``,
``luff_reference``, ``luff_servo_rate``, ``luffed_tip``, the one statement of each, shared with
the lanes)."""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from cranedrake._scalar import SCALARS
from cranedrake.params.landing import SwingNumbers
from cranedrake.physics.kinematics import check_tip_reach, feedback_tip_target, law_view
from cranedrake.physics.landing import (
    load_gate,
    luff_reference,
    luff_servo_rate,
    luffed_tip,
    rope_angle,
)

#: The ``ship`` input's elements: the tip as the ship carries it (x, y, x', y'), the ship's
#: roll and sway in the crane's plane with their rates.
SHIP = ("tip_x", "tip_y", "tip_vx", "tip_vy", "roll", "roll_rate", "sway", "sway_rate")


@TemplateSystem.define("LandingLuff_", T_list=SCALARS)
def LandingLuff_(T):
    class Impl(LeafSystem_[T]):
        """The luffing boom under the swing law (module docstring).

        Input ports: ``ship`` (``SHIP``, [m, m/s, rad, rad/s]); ``cargo``, the landing plant's
        state [x, y, x', y', L, L'] (``systems.LandingPlant``); ``delayed_cable`` [theta,
        theta', theta''] of the rope's angle tau ago (Drake's ``DiscreteTimeDelay``;
        theta'' unread); ``tension`` [T], the load cell [N]. State: [beta], the luff [rad];
        discrete, the feedback's gate (``physics.landing.load_gate`` of the tension, sampled
        every ``sample_period`` [s] with the law; 1 at the start). Output ports: ``tip`` [x, y,
        x', y'] (the plant's ``tip``); ``cable`` [theta, theta', 0] of the rope now (into the
        delay); ``boom`` [beta, beta', beta_r] [rad, rad/s, rad]. A reference beyond the boom's
        reach raises ``kinematics.UnreachableTipTarget``.
        """

        def _construct(self, numbers: SwingNumbers, sample_period: float, converter=None):
            LeafSystem_[T].__init__(self, converter)
            if not isinstance(numbers, SwingNumbers) or numbers.on < 0.5:
                raise TypeError(
                    "numbers must be the SwingNumbers of a swing law "
                    "(params.landing.swing_numbers of a LandingSwing)"
                )
            self.numbers, self.sample_period = numbers, sample_period
            self.DeclareContinuousState(1)
            self.gate_index = self.DeclareDiscreteState(np.ones(1))
            self.DeclarePeriodicDiscreteUpdateEvent(sample_period, 0.0, self._sample_gate)
            self.ship_input = self.DeclareVectorInputPort("ship", len(SHIP))
            self.cargo_input = self.DeclareVectorInputPort("cargo", 6)
            self.delayed_cable_input = self.DeclareVectorInputPort("delayed_cable", 3)
            self.tension_input = self.DeclareVectorInputPort("tension", 1)
            # the outputs read the gate's state, not the load cell (no loop through the plant)
            needs = {
                self.all_state_ticket(), self.ship_input.ticket(), self.cargo_input.ticket(),
                self.delayed_cable_input.ticket(),
            }  # fmt: skip
            self.tip_output = self.DeclareVectorOutputPort(
                "tip", 4, self.CalcTip, prerequisites_of_calc=needs
            )
            self.cable_output = self.DeclareVectorOutputPort(
                "cable", 3, self.CalcCable, prerequisites_of_calc=needs
            )
            self.boom_output = self.DeclareVectorOutputPort(
                "boom", 3, self.CalcBoom, prerequisites_of_calc=needs
            )

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other.numbers, other.sample_period, converter=converter)

        def _sample_gate(self, context, state):
            tension = self.tension_input.Eval(context)[0]
            gate = load_gate(tension, self.numbers.gate_tension) + 0.0 * tension  # T-typed
            state.get_mutable_vector(self.gate_index).SetFromVector(np.array([gate]))

        def _boom(self, context):
            """(beta, beta', beta_r), the reference checked within reach."""
            p = self.numbers
            ship = self.ship_input.Eval(context)
            cargo = self.cargo_input.Eval(context)
            delayed = self.delayed_cable_input.Eval(context)
            roll, sway = (ship[4], ship[5]), (ship[6], ship[7])
            gate = context.get_discrete_state(self.gate_index)[0]
            target = feedback_tip_target((delayed[0], 0.0, 0.0), p.x0, p.gain * gate * cargo[4])
            view = law_view((roll[0], 0.0, 0.0), (sway[0], 0.0, 0.0), p.weight,
                            p.cancel_translation > 0.5)  # fmt: skip
            check_tip_reach(target[0] - view[1][0], view[0][0], p.d, p.phi, p.boom_length)
            ref, ref_rate = luff_reference(delayed, roll, sway, cargo[4], p, gate)
            beta = context.get_continuous_state_vector()[0]
            return beta, luff_servo_rate(beta, ref, ref_rate, p), ref, ship

        def _tip(self, context):
            beta, rate, _, ship = self._boom(context)
            return luffed_tip(ship[:4], (ship[4], ship[5]), beta, rate, self.numbers)

        def DoCalcTimeDerivatives(self, context, derivatives):
            _, rate, _, _ = self._boom(context)
            derivatives.get_mutable_vector().SetFromVector(np.array([rate]))

        def CalcTip(self, context, output):
            output.SetFromVector(np.array(self._tip(context)))

        def CalcCable(self, context, output):
            tip = self._tip(context)
            x = self.cargo_input.Eval(context)
            theta, rate = rope_angle(x[0], x[1], x[2], x[3], *tip)
            output.SetFromVector(np.array([theta, rate, 0.0 * rate]))

        def CalcBoom(self, context, output):
            beta, rate, ref, _ = self._boom(context)
            output.SetFromVector(np.array([beta, rate, ref]))

        def set_luff(self, context, beta):
            """Set the luff [rad] in this system's context."""
            context.get_mutable_continuous_state_vector().SetFromVector(np.array([beta]))

    return Impl


LandingLuff = LandingLuff_[None]
