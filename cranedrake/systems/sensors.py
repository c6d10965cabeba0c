"""The scale model's sensors and the friction of its boom motor (thesis sections 6.2, ch 7):
a tilt sensor sampled at 20 samples/s, quantized optical encoders, the motor's friction.
Each is a LeafSystem with its own parameters; the experiment's builder leaves any of them
out to make it ideal."""

from __future__ import annotations

import math

import numpy as np
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from cranedrake._scalar import SCALARS
from cranedrake._scalar import value_of as _value


def _check_period(period):
    if not (math.isfinite(period) and period > 0):
        raise ValueError(f"sample_period must be > 0 s; got {period!r}")


def quantize(angle, resolution):
    """An encoder's reading of ``angle``: the nearest multiple of ``resolution``."""
    return resolution * math.floor(angle / resolution + 0.5)


def sampled_rate(reading, previous, period):
    """The rate a sampled sensor reports: the backward difference of its last two readings."""
    return (reading - previous) / period


@TemplateSystem.define("SampledTiltSensor_", T_list=SCALARS)
def SampledTiltSensor_(T):
    class Impl(LeafSystem_[T]):
        """A tilt sensor read every ``sample_period`` (the thesis's: 20 samples per second).

        Input ``roll`` [alpha, alpha', alpha'']; only alpha is sensed. Output
        ``measured_roll`` [alpha_k, (alpha_k - alpha_{k-1}) / T_s, 0]: the last reading, the
        rate by backward difference, no acceleration, all held between readings; output
        ``readings`` [n]: how many readings it has taken (an observer corrects with a new
        one, ``systems.CableAngleObserver``).
        """

        def _construct(self, sample_period: float = 0.05, converter=None):
            LeafSystem_[T].__init__(self, converter)
            _check_period(sample_period)
            self.sample_period = sample_period
            self.roll_input = self.DeclareVectorInputPort("roll", 3)
            self.DeclareDiscreteState(3)  # [alpha_k, alpha_{k-1}, readings]
            self.DeclarePeriodicDiscreteUpdateEvent(sample_period, 0.0, self.Sample)
            self.measured_roll_output = self.DeclareVectorOutputPort(
                "measured_roll", 3, self.CalcMeasured, prerequisites_of_calc={self.xd_ticket()}
            )
            self.readings_output = self.DeclareVectorOutputPort(
                "readings",
                1,
                lambda c, o: o.SetFromVector(c.get_discrete_state_vector().value()[2:]),
                prerequisites_of_calc={self.xd_ticket()},
            )

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other.sample_period, converter=converter)

        def Sample(self, context, discrete_state):
            old = context.get_discrete_state_vector().CopyToVector()
            discrete_state.get_mutable_vector().SetFromVector(
                np.array([self.roll_input.Eval(context)[0], old[0], old[2] + 1.0])
            )

        def CalcMeasured(self, context, output):
            a, a_prev, _ = context.get_discrete_state_vector().CopyToVector()
            output.SetFromVector(
                np.array([a, sampled_rate(a, a_prev, self.sample_period), 0.0 * a])
            )

    return Impl


SampledTiltSensor = SampledTiltSensor_[None]


@TemplateSystem.define("Encoder_", T_list=SCALARS)
def Encoder_(T):
    class Impl(LeafSystem_[T]):
        """Optical encoders read every ``sample_period``: each angle quantized to
        ``resolution`` (e.g. 2 pi / 4000 for a 1000-line encoder read in quadrature).

        Input ``angle`` [n angles, rad]; output ``measured`` [q (n), (q_k - q_{k-1}) / T_s (n),
        0 (n)]: the readings, their rates by backward difference, no acceleration. The
        quantization is piecewise constant, so its derivative (AutoDiffXd) is zero.
        """

        def _construct(
            self, resolution: float, sample_period: float, size: int = 1, converter=None
        ):
            LeafSystem_[T].__init__(self, converter)
            if not (math.isfinite(resolution) and resolution > 0):
                raise ValueError(f"encoder resolution must be > 0 rad; got {resolution!r}")
            _check_period(sample_period)
            self.resolution, self.sample_period, self.size = resolution, sample_period, size
            self.angle_input = self.DeclareVectorInputPort("angle", size)
            self.DeclareDiscreteState(2 * size)  # [q_k, q_{k-1}]
            self.DeclarePeriodicDiscreteUpdateEvent(sample_period, 0.0, self.Sample)
            self.measured_output = self.DeclareVectorOutputPort(
                "measured", 3 * size, self.CalcMeasured, prerequisites_of_calc={self.xd_ticket()}
            )

        def _construct_copy(self, other, converter=None):
            Impl._construct(
                self, other.resolution, other.sample_period, other.size, converter=converter
            )

        def quantize(self, angle):
            return quantize(float(_value(angle)), self.resolution)

        def Sample(self, context, discrete_state):
            old = context.get_discrete_state_vector().CopyToVector()
            n = self.size
            q = [self.quantize(a) + 0.0 * old[0] for a in self.angle_input.Eval(context)]
            discrete_state.get_mutable_vector().SetFromVector(np.concatenate([q, old[:n]]))

        def CalcMeasured(self, context, output):
            x = context.get_discrete_state_vector().CopyToVector()
            n = self.size
            q, q_prev = x[:n], x[n:]
            output.SetFromVector(
                np.concatenate([q, sampled_rate(q, q_prev, self.sample_period), 0.0 * q])
            )

    return Impl


Encoder = Encoder_[None]


@TemplateSystem.define("BoomMotorFriction_", T_list=SCALARS)
def BoomMotorFriction_(T):
    class Impl(LeafSystem_[T]):
        """Coulomb friction of the boom motor and its pulleys, felt at the boom: the dead zone
        the thesis reports ("hard to operate the motor at slow speeds", ch 7).

            tau_out = tau_drive - F_c tanh(beta' / w_s)

        ``friction`` F_c [N m at the boom] >= 0; ``smoothing_rate`` w_s [rad/s] > 0 rounds the
        sign function so the dynamics stay integrable (the boom sticks, to within w_s, while
        |tau_drive - tau_load| < F_c). Inputs ``drive_torque`` [N m], ``boom_rate``
        [beta'] (rad/s); output ``boom_torque``.
        """

        def _construct(self, friction: float, smoothing_rate: float = 0.01, converter=None):
            LeafSystem_[T].__init__(self, converter)
            if not (math.isfinite(friction) and friction >= 0):
                raise ValueError(f"friction must be >= 0 N m; got {friction!r}")
            if not (math.isfinite(smoothing_rate) and smoothing_rate > 0):
                raise ValueError(f"smoothing_rate must be > 0 rad/s; got {smoothing_rate!r}")
            self.friction, self.smoothing_rate = friction, smoothing_rate
            self.drive_torque_input = self.DeclareVectorInputPort("drive_torque", 1)
            self.boom_rate_input = self.DeclareVectorInputPort("boom_rate", 1)
            self.boom_torque_output = self.DeclareVectorOutputPort(
                "boom_torque", 1, self.CalcTorque
            )

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other.friction, other.smoothing_rate, converter=converter)

        def CalcTorque(self, context, output):
            tau = self.drive_torque_input.Eval(context)[0]
            rate = self.boom_rate_input.Eval(context)[0]
            output.SetFromVector(
                np.array([tau - self.friction * np.tanh(rate / self.smoothing_rate)])
            )

    return Impl


BoomMotorFriction = BoomMotorFriction_[None]


@TemplateSystem.define("Backlash_", T_list=SCALARS)
def Backlash_(T):
    class Impl(LeafSystem_[T]):
        """Gearhead backlash (the platform's 0.17 deg, section 2.4), sampled every
        ``sample_period``: the output follows the input only once the gap of ``width`` is
        taken up, y <- x - w/2 if x - y > w/2, x + w/2 if x - y < -w/2, else y.

        Input ``u`` (n), output ``y`` (n); discrete state y.
        """

        def _construct(self, width: float, sample_period: float, size: int = 1, converter=None):
            LeafSystem_[T].__init__(self, converter)
            if not (math.isfinite(width) and width >= 0):
                raise ValueError(f"backlash width must be >= 0 rad; got {width!r}")
            _check_period(sample_period)
            self.width, self.sample_period, self.size = width, sample_period, size
            self.u_input = self.DeclareVectorInputPort("u", size)
            self.DeclareDiscreteState(size)
            self.DeclarePeriodicDiscreteUpdateEvent(sample_period, 0.0, self.Update)
            self.y_output = self.DeclareVectorOutputPort(
                "y",
                size,
                lambda c, o: o.SetFromVector(c.get_discrete_state_vector().value()),
                prerequisites_of_calc={self.xd_ticket()},
            )

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other.width, other.sample_period, other.size, converter=converter)

        def Update(self, context, discrete_state):
            half = 0.5 * self.width
            y = context.get_discrete_state_vector().CopyToVector()
            x = self.u_input.Eval(context)
            new = [
                xi - half if xi - yi > half else (xi + half if xi - yi < -half else yi)
                for xi, yi in zip(x, y)
            ]
            discrete_state.get_mutable_vector().SetFromVector(np.array(new))

    return Impl


Backlash = Backlash_[None]
