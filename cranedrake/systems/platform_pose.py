"""Plunge distance and deck normal from heave and rotation (thesis eqs 3.36-3.41)."""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from cranedrake._scalar import SCALARS
from cranedrake.params import CarpalWrist


def platform_pose(heave, rotation, wrist: CarpalWrist, cg_offset):
    """(plunge p_d, deck normal d3, parasitic surge and sway) for the wrist.

    B at the basal plate's centre, b3 up. The simulated centre of gravity G sits in the initial
    midplane, G = (G_x, G_y, p_d(0) + h); the deck's origin starts at G + GD' with
    GD' = (-G_x, -G_y, p_d(0)), and turns with the ship about G: GD = R^T GD' (eq 3.36; R of
    eq 3.2 maps b to d, so a body-fixed vector's B components are R^T times its initial ones;
    the thesis writes [R] GD'). Then (eqs 3.37, 3.41)

        z = p_d(0) + h + GD . b3,        p_d = z / (1 + b3 . d3).

    The wrist puts the deck's origin at p_d (b3 + d3): its height is z, but its horizontal
    position differs from G_xy + GD_xy by the parasitic surge and sway eq 3.41 admits.
    ``rotation`` is R as a 3x3 array (or its 9 entries row by row).
    """
    R = np.asarray(rotation).reshape(3, 3)
    p0 = wrist.home_plunge
    gx, gy = cg_offset
    gd = R.T @ np.array([-gx, -gy, p0])
    z = p0 + heave + gd[2]
    d3 = R[2, :]
    plunge = z / (1.0 + d3[2])
    surge = plunge * d3[0] - (gx + gd[0])
    sway = plunge * d3[1] - (gy + gd[1])
    return plunge, d3, (surge, sway)


@TemplateSystem.define("PlatformPose_", T_list=SCALARS)
def PlatformPose_(T):
    class Impl(LeafSystem_[T]):
        """Eqs 3.36-3.41 as a system (see ``platform_pose``).

        Input ports: ``heave`` [h, h', h''] (m; only h is used), ``rotation`` (R of eq 3.2,
        row by row). Output ports: ``plunge`` [p_d] (m), ``deck_normal`` [d3 in B],
        ``parasitic_translation`` [surge, sway] (m). Parameter: the simulated CG's horizontal
        offset (G_x, G_y) from the base's centre [m].
        """

        def _construct(self, wrist: CarpalWrist, cg_offset=(0.0, 0.0), converter=None):
            LeafSystem_[T].__init__(self, converter)
            self.wrist = wrist
            self.cg_offset = tuple(float(v) for v in cg_offset)
            self.heave_input = self.DeclareVectorInputPort("heave", 3)
            self.rotation_input = self.DeclareVectorInputPort("rotation", 9)
            self.plunge_output = self.DeclareVectorOutputPort(
                "plunge", 1, lambda c, o: o.SetFromVector([self._pose(c)[0]])
            )
            self.deck_normal_output = self.DeclareVectorOutputPort(
                "deck_normal", 3, lambda c, o: o.SetFromVector(self._pose(c)[1])
            )
            self.parasitic_output = self.DeclareVectorOutputPort(
                "parasitic_translation", 2, lambda c, o: o.SetFromVector(np.array(self._pose(c)[2]))
            )

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other.wrist, other.cg_offset, converter=converter)

        def _pose(self, context):
            return platform_pose(
                self.heave_input.Eval(context)[0],
                self.rotation_input.Eval(context),
                self.wrist,
                self.cg_offset,
            )

    return Impl


PlatformPose = PlatformPose_[None]
