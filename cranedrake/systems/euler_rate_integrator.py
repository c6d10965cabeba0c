"""Body rates to 3-2-1 Euler angles and the rotation matrix (thesis eqs 3.2, 3.8)."""

from __future__ import annotations

import math

import numpy as np
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from cranedrake._scalar import SCALARS, value_of
from cranedrake.physics.rotation import euler_rates, rotation_matrix


class PitchSingularity(RuntimeError):
    """The 3-2-1 Euler angles are singular at pitch = +-90 deg (eq 3.8 divides by cos)."""


@TemplateSystem.define("EulerRateIntegrator_", T_list=SCALARS)
def EulerRateIntegrator_(T):
    class Impl(LeafSystem_[T]):
        """Integrates eq 3.8: body rates in, Euler angles and rotation matrix out.

        Input port ``body_rates`` [p, q, r] (rad/s, about d1, d2, d3). State and output
        ``euler_angles`` [phi, theta, psi] (roll, pitch, yaw; rad). Output ``rotation``: R of
        eq 3.2 (d = R b), 9 entries row by row. Raises ``PitchSingularity`` when |pitch|
        exceeds ``pitch_limit`` (default 85 deg), before eq 3.8 blows up at 90 deg.
        """

        def _construct(self, pitch_limit: float = math.radians(85.0), converter=None):
            LeafSystem_[T].__init__(self, converter)
            if not (0 < pitch_limit < math.pi / 2):
                raise ValueError(f"pitch_limit must be in (0, pi/2) rad; got {pitch_limit!r}")
            self.pitch_limit = pitch_limit
            self.DeclareContinuousState(3)
            self.body_rates_input = self.DeclareVectorInputPort("body_rates", 3)
            state = {self.xc_ticket()}
            self.euler_angles_output = self.DeclareVectorOutputPort(
                "euler_angles", 3, self.CalcEulerAngles, prerequisites_of_calc=state
            )
            self.rotation_output = self.DeclareVectorOutputPort(
                "rotation", 9, self.CalcRotation, prerequisites_of_calc=state
            )

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other.pitch_limit, converter=converter)

        def DoCalcTimeDerivatives(self, context, derivatives):
            phi, theta, psi = context.get_continuous_state_vector().CopyToVector()
            if abs(theta) > self.pitch_limit:
                raise PitchSingularity(
                    f"pitch {math.degrees(value_of(theta)):.2f} deg at t = "
                    f"{value_of(context.get_time()):.4g}"
                    f" s exceeds pitch_limit {math.degrees(self.pitch_limit):.1f} deg: the 3-2-1 "
                    "Euler angles are singular at +-90 deg (eq 3.8)"
                )
            p, q, r = self.body_rates_input.Eval(context)
            derivatives.get_mutable_vector().SetFromVector(
                np.array(euler_rates(phi, theta, psi, p, q, r))
            )

        def CalcEulerAngles(self, context, output):
            output.SetFromVector(context.get_continuous_state_vector().CopyToVector())

        def CalcRotation(self, context, output):
            phi, theta, psi = context.get_continuous_state_vector().CopyToVector()
            output.SetFromVector(rotation_matrix(phi, theta, psi).reshape(9))

    return Impl


EulerRateIntegrator = EulerRateIntegrator_[None]
