"""Kinematics of a boom that moves exactly as commanded (rigid, or ideally servoed)."""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from cranedrake._scalar import SCALARS
from cranedrake.params import Boom
from cranedrake.physics.kinematics import tip_motion


@TemplateSystem.define("BoomTipKinematics_", T_list=SCALARS)
def BoomTipKinematics_(T):
    class Impl(LeafSystem_[T]):
        """Boom-tip motion from the ship's roll and heave and the boom angle (eq 5.12).

        Input ports: ``roll`` [alpha, alpha', alpha''], ``heave`` [h, h', h''], ``sway``
        [s, s', s''], ``boom``
        [beta, beta', beta''] (relative to the deck). Output ``tip``: [x, y, x', y', x'', y''].
        Stateless, direct feedthrough. With a constant ``boom`` input the boom is fixed to the
        ship (the uncontrolled crane); fed by the delayed-feedback law it is an ideal boom
        that follows the law exactly.
        """

        def _construct(self, boom: Boom, converter=None):
            LeafSystem_[T].__init__(self, converter)
            self.boom = boom
            self.roll_input = self.DeclareVectorInputPort("roll", 3)
            self.heave_input = self.DeclareVectorInputPort("heave", 3)
            self.sway_input = self.DeclareVectorInputPort("sway", 3)
            self.boom_input = self.DeclareVectorInputPort("boom", 3)
            self.tip_output = self.DeclareVectorOutputPort("tip", 6, self.CalcTip)

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other.boom, converter=converter)

        def CalcTip(self, context, output):
            b = self.boom
            output.SetFromVector(
                np.array(
                    tip_motion(
                        self.roll_input.Eval(context),
                        self.heave_input.Eval(context),
                        self.boom_input.Eval(context),
                        b.pivot_distance,
                        b.pivot_angle,
                        b.length,
                        self.sway_input.Eval(context),
                    )
                )
            )

    return Impl


BoomTipKinematics = BoomTipKinematics_[None]
