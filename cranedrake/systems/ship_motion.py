"""Sinusoidal ship motion: roll, pitch, heave and sway, each with its rate and acceleration.

The diagrams build their ship source from Drake primitives (``seas.AddShipMotionComponents``,
of which the sinusoidal sea is a special case); this LeafSystem stays as the reference that
source is tested against, and ``harmonic_motion`` as the one formula of a harmonic degree of
freedom for code outside a diagram."""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from cranedrake._scalar import SCALARS
from cranedrake.params import ShipMotion


def harmonic_motion(amplitude, omega, phase, t):
    """(value, rate, acceleration) of A sin(w t + phase): one regular-sea degree of freedom."""
    arg = omega * t + phase
    s, c = np.sin(arg), np.cos(arg)
    return amplitude * s, amplitude * omega * c, -amplitude * omega * omega * s


@TemplateSystem.define("ShipMotionSource_", T_list=SCALARS)
def ShipMotionSource_(T):
    class Impl(LeafSystem_[T]):
        """Regular-sea ship motion, each degree of freedom A sin(w t + phase).

        Output ports (each [value, rate, acceleration]):
          ``roll`` [rad, rad/s, rad/s^2], ``pitch`` [rad, ...], ``heave`` [m, m/s, m/s^2],
          ``sway`` [m, m/s, m/s^2].
        """

        def _construct(self, motion: ShipMotion, converter=None):
            LeafSystem_[T].__init__(self, converter)
            if not isinstance(motion, ShipMotion):
                raise TypeError(f"motion must be a ShipMotion; got {type(motion).__name__}")
            self.motion = motion
            time = {self.time_ticket()}
            self.roll_output = self.DeclareVectorOutputPort(
                "roll", 3, self._make_calc(motion.roll), prerequisites_of_calc=time
            )
            self.pitch_output = self.DeclareVectorOutputPort(
                "pitch", 3, self._make_calc(motion.pitch), prerequisites_of_calc=time
            )
            self.heave_output = self.DeclareVectorOutputPort(
                "heave", 3, self._make_calc(motion.heave), prerequisites_of_calc=time
            )
            self.sway_output = self.DeclareVectorOutputPort(
                "sway", 3, self._make_calc(motion.sway), prerequisites_of_calc=time
            )

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other.motion, converter=converter)

        @staticmethod
        def _make_calc(harmonic):
            A, w, ph = harmonic.amplitude, harmonic.omega, harmonic.phase

            def CalcHarmonic(context, output):
                output.SetFromVector(np.array(harmonic_motion(A, w, ph, context.get_time())))

            return CalcHarmonic

    return Impl


ShipMotionSource = ShipMotionSource_[None]
