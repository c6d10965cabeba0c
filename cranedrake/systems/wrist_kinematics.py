"""The Carpal wrist's inverse kinematics (closed form) and forward kinematics (numerical
closure) as systems; the functions are in ``cranedrake.physics.carpal_wrist``."""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import LeafSystem, LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from cranedrake._scalar import SCALARS
from cranedrake.params import CarpalWrist
from cranedrake.physics.carpal_wrist import forward_kinematics, home_leg_angle, inverse_kinematics


@TemplateSystem.define("WristInverseKinematics_", T_list=SCALARS)
def WristInverseKinematics_(T):
    class Impl(LeafSystem_[T]):
        """Deck normal and plunge distance in, the three basal leg angles out.

        Input ports ``deck_normal`` [d3 in B], ``plunge`` [p_d] (m); output ``leg_angles``
        [a_1, a_2, a_3] (rad). Raises ``carpal_wrist.OutsideWorkspace`` for an unreachable
        pose.
        """

        def _construct(self, wrist: CarpalWrist, converter=None):
            LeafSystem_[T].__init__(self, converter)
            self.wrist = wrist
            self.deck_normal_input = self.DeclareVectorInputPort("deck_normal", 3)
            self.plunge_input = self.DeclareVectorInputPort("plunge", 1)
            self.leg_angles_output = self.DeclareVectorOutputPort(
                "leg_angles", 3, self.CalcLegAngles
            )

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other.wrist, converter=converter)

        def CalcLegAngles(self, context, output):
            output.SetFromVector(
                inverse_kinematics(
                    self.deck_normal_input.Eval(context),
                    self.plunge_input.Eval(context)[0],
                    self.wrist,
                )
            )

    return Impl


WristInverseKinematics = WristInverseKinematics_[None]


class WristForwardKinematics(LeafSystem):
    """Leg angles in, the achieved deck pose out, by numerical loop closure.

    Input ``leg_angles``; outputs ``deck_normal`` [d3], ``plunge`` [p_d], ``deck_origin``
    [x, y, z] (m). Each evaluation starts Newton from the last solution, so successive
    evaluations along a trajectory take a couple of iterations. Float only (it is a
    measurement on the loop's output side, never inside a linearized loop).
    """

    def __init__(self, wrist: CarpalWrist):
        super().__init__()
        self.wrist = wrist
        a0 = home_leg_angle(wrist)
        self._guess = np.array([0, 0, 0, 0, 0, 2 * wrist.home_plunge, a0, a0, a0], dtype=float)
        self.leg_angles_input = self.DeclareVectorInputPort("leg_angles", 3)
        self.deck_normal_output = self.DeclareVectorOutputPort(
            "deck_normal", 3, lambda c, o: o.SetFromVector(self._pose(c).normal)
        )
        self.plunge_output = self.DeclareVectorOutputPort(
            "plunge", 1, lambda c, o: o.SetFromVector([self._pose(c).plunge])
        )
        self.deck_origin_output = self.DeclareVectorOutputPort(
            "deck_origin", 3, lambda c, o: o.SetFromVector(self._pose(c).origin)
        )

    def _pose(self, context):
        pose = forward_kinematics(self.leg_angles_input.Eval(context), self.wrist, self._guess)
        self._guess = np.concatenate([_rotvec(pose.rotation), pose.origin, pose.distal_leg_angles])
        return pose


def _rotvec(rot: np.ndarray) -> np.ndarray:
    """Rotation vector of a rotation matrix (angle below pi)."""
    angle = np.arccos(np.clip((np.trace(rot) - 1) / 2, -1.0, 1.0))
    if angle < 1e-12:
        return np.zeros(3)
    axis = np.array([rot[2, 1] - rot[1, 2], rot[0, 2] - rot[2, 0], rot[1, 0] - rot[0, 1]])
    return axis * angle / (2 * np.sin(angle))
