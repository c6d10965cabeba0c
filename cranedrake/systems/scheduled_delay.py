"""A delay line whose delay follows the hoist: tau(t) = tau_0 sqrt(l(t) / l_0), so that the
delayed feedback keeps its place in the pendulum's period (tau / T, the coordinate of the
stability charts, Figs 5.2, 5.3) while the cable length changes."""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import BasicVector_, LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from cranedrake._scalar import SCALARS
from cranedrake._scalar import value_of as _value


def steps_at(l, l0, steps0, most):
    """n = floor(N_0 sqrt(l / l_0) + 1/2), in [1, ``most``]: the delay in sample periods at
    cable length ``l`` [m] (a float) for N_0 periods at l_0 (plain arithmetic: it runs compiled
    in the landing lanes)."""
    n = int(np.floor(steps0 * np.sqrt(l / l0) + 0.5))
    return min(max(n, 1), most)


def scheduled_steps(l, l0: float, steps0: int, most: int) -> int:
    """``steps_at`` of the value of ``l`` (a float or an AutoDiffXd)."""
    return int(steps_at(_value(l), l0, steps0, most))


@TemplateSystem.define("ScheduledDelayLine_", T_list=SCALARS)
def ScheduledDelayLine_(T):
    class Impl(LeafSystem_[T]):
        """A shift register of the last ``most`` + 1 samples of a ``size``-vector, sampled
        every ``period`` (as Drake's ``DiscreteTimeDelay(period, N, size)``, which it equals
        while l = l_0: its output is the sample of n = ``scheduled_steps`` periods ago).

        Input ports: ``signal`` (``size``), ``hoist`` [l, l', l''].
        Output port: ``delayed`` (``size``), the sample n(l(t)) periods old.
        Discrete state: the samples, newest first.
        """

        def _construct(
            self, period: float, steps0: int, l0: float, most: int, size: int = 3, converter=None
        ):
            LeafSystem_[T].__init__(self, converter)
            if not (steps0 >= 1 and most >= steps0):
                raise ValueError(f"need 1 <= steps0 <= most; got steps0 = {steps0}, most = {most}")
            self.period, self.steps0, self.l0, self.most, self.size = (
                period,
                steps0,
                l0,
                most,
                size,
            )
            self.signal_input = self.DeclareVectorInputPort("signal", size)
            self.hoist_input = self.DeclareVectorInputPort("hoist", 3)
            self.state_index = self.DeclareDiscreteState(size * (most + 1))
            self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._shift)
            self.delayed_output = self.DeclareVectorOutputPort(
                "delayed",
                BasicVector_[T](size),
                self.CalcDelayed,
                prerequisites_of_calc={self.xd_ticket(), self.hoist_input.ticket()},
            )

        def _construct_copy(self, other, converter=None):
            Impl._construct(
                self,
                other.period,
                other.steps0,
                other.l0,
                other.most,
                other.size,
                converter=converter,
            )

        def _shift(self, context, state):
            samples = context.get_discrete_state(self.state_index).CopyToVector()
            fresh = self.signal_input.Eval(context)
            state.get_mutable_vector(self.state_index).SetFromVector(
                np.concatenate([fresh, samples[: -self.size]])
            )

        def CalcDelayed(self, context, output):
            n = scheduled_steps(self.hoist_input.Eval(context)[0], self.l0, self.steps0, self.most)
            samples = context.get_discrete_state(self.state_index).CopyToVector()
            output.SetFromVector(samples[self.size * n : self.size * (n + 1)])

    return Impl


ScheduledDelayLine = ScheduledDelayLine_[None]
