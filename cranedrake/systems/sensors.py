"""The scale model's sensors and the friction of its boom motor (thesis sections 6.2, ch 7):
a tilt sensor sampled at 20 samples/s, quantized optical encoders, a friction dead zone.
Each is a LeafSystem with its own parameters; the experiment's builder leaves any of them
out to make it ideal."""

from __future__ import annotations

import math

import numpy as np
from pydrake.systems.framework import BasicVector_, LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from ._scalars import SCALARS


def _value(x) -> float:
    return float(x.value()) if hasattr(x, "value") else float(x)


def _check_period(period):
    if not (math.isfinite(period) and period > 0):
        raise ValueError(f"sample_period must be > 0 s; got {period!r}")


@TemplateSystem.define("SampledTiltSensor_", T_list=SCALARS)
def SampledTiltSensor_(T):
    class Impl(LeafSystem_[T]):
        """A tilt sensor read every ``sample_period`` (the thesis's: 20 samples per second).

        Input ``roll`` [alpha, alpha', alpha'']; only alpha is sensed. Output
        ``measured_roll`` [alpha_k, (alpha_k - alpha_{k-1}) / T_s, 0]: the last reading, the
        rate by backward difference, no acceleration, all held between readings.
        """

        def _construct(self, sample_period: float = 0.05, converter=None):
            LeafSystem_[T].__init__(self, converter)
            _check_period(sample_period)
            self.sample_period = sample_period
            self.roll_input = self.DeclareVectorInputPort("roll", 3)
            self.DeclareDiscreteState(2)  # [alpha_k, alpha_{k-1}]
            self.DeclarePeriodicDiscreteUpdateEvent(sample_period, 0.0, self.Sample)
            self.measured_roll_output = self.DeclareVectorOutputPort(
                "measured_roll", 3, self.CalcMeasured, prerequisites_of_calc={self.xd_ticket()})

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other.sample_period, converter=converter)

        def Sample(self, context, discrete_state):
            old = context.get_discrete_state_vector().CopyToVector()
            discrete_state.get_mutable_vector().SetFromVector(
                np.array([self.roll_input.Eval(context)[0], old[0]]))

        def CalcMeasured(self, context, output):
            a, a_prev = context.get_discrete_state_vector().CopyToVector()
            output.SetFromVector(np.array([a, (a - a_prev) / self.sample_period, 0.0 * a]))

    return Impl


SampledTiltSensor = SampledTiltSensor_[None]


@TemplateSystem.define("Encoder_", T_list=SCALARS)
def Encoder_(T):
    class Impl(LeafSystem_[T]):
        """An optical encoder read every ``sample_period``: the angle quantized to
        ``resolution`` (e.g. 2 pi / 4000 for a 1000-line encoder read in quadrature).

        Input ``angle`` [rad]; output ``measured`` [q_k, (q_k - q_{k-1}) / T_s, 0]. The
        quantization is piecewise constant, so its derivative (AutoDiffXd) is zero.
        """

        def _construct(self, resolution: float, sample_period: float, converter=None):
            LeafSystem_[T].__init__(self, converter)
            if not (math.isfinite(resolution) and resolution > 0):
                raise ValueError(f"encoder resolution must be > 0 rad; got {resolution!r}")
            _check_period(sample_period)
            self.resolution = resolution
            self.sample_period = sample_period
            self.angle_input = self.DeclareVectorInputPort("angle", 1)
            self.DeclareDiscreteState(2)
            self.DeclarePeriodicDiscreteUpdateEvent(sample_period, 0.0, self.Sample)
            self.measured_output = self.DeclareVectorOutputPort(
                "measured", 3, self.CalcMeasured, prerequisites_of_calc={self.xd_ticket()})

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other.resolution, other.sample_period, converter=converter)

        def quantize(self, angle):
            return self.resolution * round(_value(angle) / self.resolution)

        def Sample(self, context, discrete_state):
            old = context.get_discrete_state_vector().CopyToVector()
            q = self.quantize(self.angle_input.Eval(context)[0])
            discrete_state.get_mutable_vector().SetFromVector(np.array([q + 0.0 * old[0], old[0]]))

        def CalcMeasured(self, context, output):
            q, q_prev = context.get_discrete_state_vector().CopyToVector()
            output.SetFromVector(np.array([q, (q - q_prev) / self.sample_period, 0.0 * q]))

    return Impl


Encoder = Encoder_[None]


@TemplateSystem.define("DeadZone_", T_list=SCALARS)
def DeadZone_(T):
    class Impl(LeafSystem_[T]):
        """Friction dead zone of a motor: y = 0 for |u| <= w, else u - w sign(u).

        Input ``u``, output ``y`` (same size); ``width`` w >= 0 in the units of u.
        """

        def _construct(self, width: float, size: int = 1, converter=None):
            LeafSystem_[T].__init__(self, converter)
            if not (math.isfinite(width) and width >= 0):
                raise ValueError(f"dead-zone width must be >= 0; got {width!r}")
            self.width, self.size = width, size
            self.u_input = self.DeclareVectorInputPort("u", size)
            self.y_output = self.DeclareVectorOutputPort("y", size, self.CalcY)

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other.width, other.size, converter=converter)

        def CalcY(self, context, output):
            w = self.width
            u = self.u_input.Eval(context)
            output.SetFromVector(np.array([
                (ui - w if ui > w else (ui + w if ui < -w else 0.0 * ui)) for ui in u]))

    return Impl


DeadZone = DeadZone_[None]
