"""Friction that sticks and slips (Karnopp's model), for the scale model's boom drive: the
"significant dead zone in the motor due to friction, making it hard to operate the motor at
slow speeds" of the thesis's conclusions (ch 7).

Karnopp (1985): within a small band of rates, |v| < ``band``, the body is taken as stuck, and
friction is whatever holds it still, up to the breakaway level F_s:

    stuck (|v| < band):   F_f = clip(F_hold - F_drive, -F_s, F_s),
    sliding:              F_f = -(F_c sign(v) + b v),

with F_hold the force (torque) that holds the body still against everything but friction and
drive, F_c <= F_s the sliding (Coulomb) level and b a viscous coefficient. A stuck body whose
drive exceeds the breakaway level starts to move against F_s; once moving it feels F_c. It is
the standard way to get true sticking from an explicit integrator (no smoothing of sign(v):
``BoomMotorFriction`` is that smoothed model), at the price of a discontinuity at the band's
edge, which Drake's error-controlled integrators step through.

``StickSlipFriction`` is the element: inputs the drive's force, the holding force and the
rate; output the net force drive + friction on the body. For the boom, F_hold is the torque
that gives beta'' = 0 (``holding_torque_now``: ``computed_torque`` with no commanded
acceleration, the plant's own dynamics).
"""

from __future__ import annotations

import math

import numpy as np
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from cranedrake._scalar import SCALARS
from cranedrake.params import Crane, require
from cranedrake.systems.boom_cargo_plant import with_reflected_inertia
from cranedrake.systems.computed_torque import computed_torque


def karnopp_friction(rate, drive, holding, breakaway, coulomb, viscous, band):
    """The friction force of the module docstring."""
    if abs(rate) < band:
        need = holding - drive
        return max(min(need, breakaway), -breakaway)
    return -(coulomb * np.sign(rate) + viscous * rate)


def holding_torque_now(q, v, roll, heave, sway, p):
    """The luff torque that gives the boom no acceleration at this state and ship motion
    (``computed_torque`` with a commanded acceleration of zero)."""
    return computed_torque(q, v, (0.0, 0.0, 0.0), roll, heave, sway, p, 0.0, 0.0)


@TemplateSystem.define("StickSlipFriction_", T_list=SCALARS)
def StickSlipFriction_(T):
    class Impl(LeafSystem_[T]):
        """Karnopp stick-slip friction (module docstring).

        Parameters: ``breakaway`` F_s >= ``coulomb`` F_c >= 0, ``viscous`` b >= 0 (force per
        unit rate), ``band`` > 0 (the rates taken as stuck). Inputs ``drive`` [F_drive],
        ``holding`` [F_hold], ``rate`` [v]; output ``net`` [F_drive + F_f].
        """

        def _construct(
            self,
            breakaway: float,
            coulomb: float,
            viscous: float = 0.0,
            band: float = 1e-4,
            converter=None,
        ):
            LeafSystem_[T].__init__(self, converter)
            require(math.isfinite(coulomb) and coulomb >= 0, "coulomb", ">= 0", coulomb)
            require(
                math.isfinite(breakaway) and breakaway >= coulomb,
                "breakaway",
                f">= the coulomb level {coulomb:g}",
                breakaway,
            )
            require(math.isfinite(viscous) and viscous >= 0, "viscous", ">= 0", viscous)
            require(math.isfinite(band) and band > 0, "band", "> 0 (a rate)", band)
            self.levels = (float(breakaway), float(coulomb), float(viscous), float(band))
            self.drive_input = self.DeclareVectorInputPort("drive", 1)
            self.holding_input = self.DeclareVectorInputPort("holding", 1)
            self.rate_input = self.DeclareVectorInputPort("rate", 1)
            self.net_output = self.DeclareVectorOutputPort("net", 1, self.CalcNet)

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, *other.levels, converter=converter)

        def CalcNet(self, context, output):
            drive = self.drive_input.Eval(context)[0]
            friction = karnopp_friction(
                self.rate_input.Eval(context)[0],
                drive,
                self.holding_input.Eval(context)[0],
                *self.levels,
            )
            output.SetFromVector(np.array([drive + friction]))

    return Impl


StickSlipFriction = StickSlipFriction_[None]


@TemplateSystem.define("BoomHoldingTorque_", T_list=SCALARS)
def BoomHoldingTorque_(T):
    class Impl(LeafSystem_[T]):
        """The torque that holds the boom-cargo plant's boom still now
        (``holding_torque_now``; ``reflected_inertia`` as the plant's): inputs ``boom_state``
        [beta, beta'], ``cable_state``
        [theta, theta'], ``roll``, ``heave``, ``sway``; output ``holding`` [N m]."""

        def _construct(self, crane: Crane, reflected_inertia: float = 0.0, converter=None):
            LeafSystem_[T].__init__(self, converter)
            require(isinstance(crane, Crane), "crane", "a params.Crane", crane, "crane")
            self.crane, self.reflected_inertia = crane, float(reflected_inertia)
            self.numbers = with_reflected_inertia(crane.numbers, reflected_inertia)
            self.boom_state_input = self.DeclareVectorInputPort("boom_state", 2)
            self.cable_state_input = self.DeclareVectorInputPort("cable_state", 2)
            self.roll_input = self.DeclareVectorInputPort("roll", 3)
            self.heave_input = self.DeclareVectorInputPort("heave", 3)
            self.sway_input = self.DeclareVectorInputPort("sway", 3)
            self.holding_output = self.DeclareVectorOutputPort("holding", 1, self.CalcHolding)

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other.crane, other.reflected_inertia, converter=converter)

        def CalcHolding(self, context, output):
            boom = self.boom_state_input.Eval(context)
            cable = self.cable_state_input.Eval(context)
            output.SetFromVector(
                np.array(
                    [
                        holding_torque_now(
                            (boom[0], cable[0]),
                            (boom[1], cable[1]),
                            self.roll_input.Eval(context),
                            self.heave_input.Eval(context),
                            self.sway_input.Eval(context),
                            self.numbers,
                        )
                    ]
                )
            )

    return Impl


BoomHoldingTorque = BoomHoldingTorque_[None]
