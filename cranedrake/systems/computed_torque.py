"""The thesis's other boom drive, never built: the luff torque computed from the crane's own
dynamics (section 5.5, eq 5.15, Fig 5.5a), with a feedback term.

Eq 5.15, T_b = I_b (beta'' + alpha'') - Sum M, asks for the torque that gives the boom the
acceleration the law's reference needs, the other moments on the boom (the cable's tension,
gravity, the pivot's motion) computed from measured quantities. In the Lagrange form of the
boom-cargo plant (``boom_cargo_plant.lagrange_terms``: M q'' = [tau, 0] - b) that torque, for
a commanded boom acceleration a_d with the cable free, is

    tau = (M11 - M12^2 / M22) a_d + b_beta - M12 b_theta / M22,

which the cargo's row (M12 beta'' + M22 theta'' = -b_theta) turns into beta'' = a_d exactly:
the cable's reaction is the M12 terms, the rest of Sum M is in b. The commanded acceleration
is the reference's (eq 5.14 differentiated twice, the law's third output) plus a feedback
term that pulls errors back,

    a_d = beta_r'' + k_d (beta_r' - beta') + k_p (beta_r - beta),
    k_p = w_c^2, k_d = 2 w_c                                (critically damped at w_c),

w_c = ``pole_over_omega0`` w0 (ASSUMPTION: 5, the PID's triple pole, so that the two drives
are compared at one bandwidth). The measured quantities are the boom's angle and rate, the
cable's angle and rate, and the ship's roll, heave and sway with their rates and
accelerations: on ideal sensors the boom follows its reference exactly; the thesis dropped the
drive because its sensors could not resolve those accelerations.
"""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from cranedrake._scalar import SCALARS
from cranedrake.params import Crane, require
from cranedrake.params.crane import PlanarNumbers
from cranedrake.systems.boom_cargo_plant import lagrange_terms

#: ASSUMPTION: the feedback term's bandwidth, in units of w0 (the PID's triple pole).
POLE_OVER_OMEGA0 = 5.0


def computed_torque_gains(crane: Crane, pole_over_omega0: float = POLE_OVER_OMEGA0) -> tuple:
    """(k_p, k_d) = (w_c^2, 2 w_c), w_c = ``pole_over_omega0`` w0 (module docstring)."""
    w_c = pole_over_omega0 * crane.cargo.natural_frequency
    return w_c * w_c, 2.0 * w_c


def computed_torque(q, v, reference, roll, heave, sway, p: PlanarNumbers, k_p, k_d):
    """The luff torque of the module docstring [N m]. ``q``, ``v``: (beta, theta) and their
    rates (measured); ``reference``: (beta_r, beta_r', beta_r''); ``roll``, ``heave``,
    ``sway``: the ship's (value, rate, acceleration) triples."""
    a_d = reference[2] + k_d * (reference[1] - v[0]) + k_p * (reference[0] - q[0])
    m11, m12, m22, b_beta, b_theta = lagrange_terms(q, v, roll, heave, p, sway)
    return (m11 - m12 * m12 / m22) * a_d + b_beta - m12 * b_theta / m22


@TemplateSystem.define("ComputedTorqueDrive_", T_list=SCALARS)
def ComputedTorqueDrive_(T):
    class Impl(LeafSystem_[T]):
        """The computed-torque luff drive (``computed_torque``).

        Input ports: ``boom_reference`` [beta_r, beta_r', beta_r''], ``boom_state`` [beta,
        beta'], ``cable_state`` [theta, theta'], ``roll``, ``heave``, ``sway`` [value, rate,
        acceleration]. Output port: ``boom_torque`` [tau] (N m).
        """

        def _construct(
            self, crane: Crane, pole_over_omega0: float = POLE_OVER_OMEGA0, converter=None
        ):
            LeafSystem_[T].__init__(self, converter)
            require(isinstance(crane, Crane), "crane", "a params.Crane", crane, "crane")
            require(
                np.isfinite(pole_over_omega0) and 0 < pole_over_omega0 <= 100,
                "pole_over_omega0",
                "in (0, 100]",
                pole_over_omega0,
            )
            self.crane, self.pole_over_omega0 = crane, float(pole_over_omega0)
            self.numbers = crane.numbers
            self.k_p, self.k_d = computed_torque_gains(crane, pole_over_omega0)
            self.reference_input = self.DeclareVectorInputPort("boom_reference", 3)
            self.boom_state_input = self.DeclareVectorInputPort("boom_state", 2)
            self.cable_state_input = self.DeclareVectorInputPort("cable_state", 2)
            self.roll_input = self.DeclareVectorInputPort("roll", 3)
            self.heave_input = self.DeclareVectorInputPort("heave", 3)
            self.sway_input = self.DeclareVectorInputPort("sway", 3)
            self.torque_output = self.DeclareVectorOutputPort("boom_torque", 1, self.CalcTorque)

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other.crane, other.pole_over_omega0, converter=converter)

        def CalcTorque(self, context, output):
            boom = self.boom_state_input.Eval(context)
            cable = self.cable_state_input.Eval(context)
            tau = computed_torque(
                (boom[0], cable[0]),
                (boom[1], cable[1]),
                self.reference_input.Eval(context),
                self.roll_input.Eval(context),
                self.heave_input.Eval(context),
                self.sway_input.Eval(context),
                self.numbers,
                self.k_p,
                self.k_d,
            )
            output.SetFromVector(np.array([tau]))

    return Impl


ComputedTorqueDrive = ComputedTorqueDrive_[None]
