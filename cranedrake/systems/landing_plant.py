"""The reduced landing model as a Drake system (issue 28): the cargo on the elastic hoist rope
over the lighter's deck, and the winch (``physics.landing.planar_derivatives``, the one
statement of its dynamics, shared with the lanes)."""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from cranedrake._scalar import SCALARS
from cranedrake.params.landing import LandingNumbers
from cranedrake.physics.landing import planar_derivatives, planar_loads

#: The state's names, in order.
STATE = ("x", "y", "vx", "vy", "paid_out", "paid_out_rate")


@TemplateSystem.define("LandingPlant_", T_list=SCALARS)
def LandingPlant_(T):
    class Impl(LeafSystem_[T]):
        """The reduced landing model (``physics.landing``).

        Input ports: ``tip`` [x, y, x', y'] of the boom tip in the crane's plane (x outboard,
        y up) [m, m/s]; ``deck`` [y_D, y_D', x_D'] of the lighter's deck under the cargo
        [m, m/s]; ``winch_command`` [u], the commanded pay-out rate [m/s] (positive lowers);
        ``wind`` [w_x, w_z], the air's velocity at the cargo [m/s] (``seas.wind``; unconnected:
        still air).
        State: [x, y, x', y', L, L'] (``STATE``: the cargo's centre, the paid-out length).
        Output ports: ``state``; ``loads`` [T, N] the rope's tension and the deck's push [N].
        """

        def _construct(self, numbers: LandingNumbers, converter=None):
            LeafSystem_[T].__init__(self, converter)
            if not isinstance(numbers, LandingNumbers):
                raise TypeError(
                    f"numbers must be LandingNumbers (params.landing.landing_numbers); got "
                    f"{type(numbers).__name__}"
                )
            self.numbers = numbers
            self.DeclareContinuousState(6)
            self.tip_input = self.DeclareVectorInputPort("tip", 4)
            self.deck_input = self.DeclareVectorInputPort("deck", 3)
            self.winch_input = self.DeclareVectorInputPort("winch_command", 1)
            self.wind_input = self.DeclareVectorInputPort("wind", 2)
            self.state_output = self.DeclareVectorOutputPort(
                "state", 6, self.CalcState, prerequisites_of_calc={self.all_state_ticket()}
            )
            self.loads_output = self.DeclareVectorOutputPort("loads", 2, self.CalcLoads)

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other.numbers, converter=converter)

        def _inputs(self, context):
            return (
                self.tip_input.Eval(context),
                self.deck_input.Eval(context),
                self.winch_input.Eval(context)[0],
            )

        def DoCalcTimeDerivatives(self, context, derivatives):
            x = context.get_continuous_state_vector().CopyToVector()
            tip, deck, command = self._inputs(context)
            still = not self.wind_input.HasValue(context)
            wind = (0.0, 0.0) if still else tuple(self.wind_input.Eval(context))
            derivatives.get_mutable_vector().SetFromVector(
                np.array(planar_derivatives(x, tip, deck, command, self.numbers, wind))
            )

        def CalcState(self, context, output):
            output.SetFromVector(context.get_continuous_state_vector().CopyToVector())

        def CalcLoads(self, context, output):
            x = context.get_continuous_state_vector().CopyToVector()
            tip, deck, _ = self._inputs(context)
            loads = planar_loads(x, tip, deck, self.numbers)
            output.SetFromVector(np.array([loads[2], loads[5]]))

        def set_state(self, context, state):
            """Set [x, y, x', y', L, L'] in this system's context."""
            context.get_mutable_continuous_state_vector().SetFromVector(np.asarray(state))

    return Impl


LandingPlant = LandingPlant_[None]
