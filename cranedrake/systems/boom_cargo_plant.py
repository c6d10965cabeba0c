"""The coupled boom-cargo plant: a rigid boom, driven by a luff torque, on the moving deck,
with the cargo pendulum hanging from its tip (the "full nonlinear equations of motion" of
thesis section 6.1)."""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from cranedrake._scalar import SCALARS
from cranedrake.params import Crane
from cranedrake.params.crane import PlanarNumbers
from cranedrake.physics.kinematics import (
    STILL,
    cargo_position,
    pivot_motion,
    tip_from_pivot,
    tip_motion,
)


def boom_cargo_accelerations(q, v, roll, heave, torque, p: PlanarNumbers, sway=STILL):
    """(beta'', theta'') of the boom-cargo plant, from Lagrange's equations.

    Generalized coordinates q = (beta, theta): the boom angle relative to the deck and the
    cable angle from the downward vertical. The ship's roll alpha(t), heave h(t) and (zero
    for the thesis's ship) sway s(t) are prescribed (rheonomic) motions of the pivot O. With gamma
    = alpha + beta,
    e = (cos gamma, sin gamma), n_g = (-sin gamma, cos gamma), u = (sin theta, -cos theta),
    n = (cos theta, sin theta):

        r_c = r_O + (L/2) e          (boom centre of mass, uniform beam)
        r_P = r_O + L e              (tip, eq 5.12)
        r_G = r_P + l u              (cargo, eq 5.1)

    Kinetic energy T = 1/2 m_b |v_c|^2 + 1/2 I_c gamma'^2 + 1/2 m |v_G|^2, potential
    V = g (m_b y_c + m y_G), generalized forces: the luff torque on beta and the linear drag
    F = -2 mu m (v_G . n) n of eq 5.2 on the cargo. Lagrange's equations give

        M(q) q'' = [tau, 0] - b(q, q', t),
        M = [[I_O + m L^2,           m L l sin(theta - gamma)],
             [m L l sin(theta - gamma),  m l^2               ]],   I_O = I_c + m_b L^2 / 4,

    where b collects every term evaluated at q'' = 0 (ship accelerations, centripetal terms,
    gravity, drag):

        b_beta  = I_O alpha'' + m_b (L/2) n_g . a_O + m_b g (L/2) cos gamma
                  + m L n_g . (a_G0 + g j + 2 mu (v_G . n) n)
        b_theta = m l (n . a_G0 + g sin theta + 2 mu v_G . n),

    a_G0 being the cargo's acceleration with q'' = 0. The second row is eq 5.3 multiplied by
    m l^2. The 2x2 system is solved by Cramer's rule (det = m l^2 (I_O + m L^2 cos^2(theta -
    gamma)) > 0), so the function runs on AutoDiffXd too. ``p`` is ``Crane.numbers`` (plain
    floats: the function also runs on numpy lanes and compiled, ``cranedrake.lanes.planar``).
    """
    return solve_lagrange(lagrange_terms(q, v, roll, heave, p, sway), torque)


def solve_lagrange(terms, torque):
    """(beta'', theta'') from M q'' = [tau, 0] - b by Cramer's rule, ``terms`` being
    ``lagrange_terms``' (M11, M12, M22, b_beta, b_theta)."""
    m11, m12, m22, b_beta, b_theta = terms
    r1 = torque - b_beta
    r2 = -b_theta
    det = m11 * m22 - m12 * m12
    return (r1 * m22 - m12 * r2) / det, (m11 * r2 - m12 * r1) / det


def lagrange_terms(q, v, roll, heave, p: PlanarNumbers, sway=STILL):
    """The mass matrix entries and the bias terms of ``boom_cargo_accelerations``.

    Returns (M11, M12, M22, b_beta, b_theta).
    """
    d, phi, L, m_b, I_O = p.d, p.phi, p.L, p.m_b, p.I_O
    m, l, mu, g = p.m, p.l, p.mu, p.g
    beta, theta = q
    beta_d, theta_d = v

    pivot = pivot_motion(roll, heave, d, phi, sway)
    aox, aoy = pivot[4], pivot[5]
    _, _, pvx, pvy, pax, pay = tip_from_pivot(pivot, roll, (beta, beta_d, 0.0), L)
    gamma = roll[0] + beta
    ngx, ngy = -np.sin(gamma), np.cos(gamma)
    st, ct = np.sin(theta), np.cos(theta)
    # Cargo velocity and its acceleration at q'' = 0.
    vgx, vgy = pvx + l * theta_d * ct, pvy + l * theta_d * st
    agx, agy = pax - l * theta_d * theta_d * st, pay + l * theta_d * theta_d * ct
    drag = 2.0 * mu * (vgx * ct + vgy * st)  # 2 mu (v_G . n)

    b_beta = (
        I_O * roll[2]
        + m_b * (L / 2) * (ngx * aox + ngy * aoy)
        + m_b * g * (L / 2) * np.cos(gamma)
        + m * L * (ngx * (agx + drag * ct) + ngy * (agy + g + drag * st))
    )
    b_theta = m * l * (ct * agx + st * agy + g * st + drag)
    m11 = I_O + m * L * L
    m12 = m * L * l * np.sin(theta - gamma)
    m22 = m * l * l
    return m11, m12, m22, b_beta, b_theta


class BoomCargoState:
    """The state [beta, theta, beta', theta'] of a boom-cargo plant (the LeafSystem and its
    compiled twin, ``systems.compiled.CompiledBoomCargoPlant``)."""

    def state_context(self, context):
        """The context that holds the state: the system's own (a compiled twin's is inside)."""
        return context

    def cable_angle(self, context):
        """theta from the state alone (the ``cable`` port would evaluate the dynamics)."""
        return self.state_context(context).get_continuous_state_vector()[1]

    def set_state(self, context, beta, theta, beta_dot=0.0, theta_dot=0.0):
        """Set [beta, theta, beta', theta'] in this system's context."""
        self.state_context(context).get_mutable_continuous_state_vector().SetFromVector(
            np.array([beta, theta, beta_dot, theta_dot])
        )


@TemplateSystem.define("BoomCargoPlant_", T_list=SCALARS)
def BoomCargoPlant_(T):
    class Impl(BoomCargoState, LeafSystem_[T]):
        """Two-degree-of-freedom boom-cargo plant (see ``boom_cargo_accelerations``).

        Input ports: ``roll`` [alpha, alpha', alpha''], ``heave`` [h, h', h''], ``sway``
        [s, s', s''], ``boom_torque`` [tau] (N m, about the pivot, positive raising the boom).
        ``reflected_inertia`` [kg m^2]: a drive's inertia added to the boom's
        (``with_reflected_inertia``).
        State: [beta, theta, beta', theta'].
        Output ports: ``boom_state`` [beta, beta'] (for the boom PID), ``cable``
        [theta, theta', theta''], ``cable_state`` [theta, theta'] (from the state alone, for
        a drive that reads the cable without an algebraic loop), ``tip`` [x, y, x', y', x'',
        y''], ``cargo_position`` [x_G, y_G].
        """

        def _construct(self, crane: Crane, reflected_inertia: float = 0.0, converter=None):
            LeafSystem_[T].__init__(self, converter)
            if not isinstance(crane, Crane):
                raise TypeError(f"crane must be a Crane; got {type(crane).__name__}")
            if not (np.isfinite(reflected_inertia) and reflected_inertia >= 0):
                raise ValueError(
                    f"reflected_inertia must be >= 0 kg m^2; got {reflected_inertia!r}"
                )
            self.crane, self.reflected_inertia = crane, float(reflected_inertia)
            self.numbers = with_reflected_inertia(crane.numbers, reflected_inertia)
            self.DeclareContinuousState(2, 2, 0)
            self.roll_input = self.DeclareVectorInputPort("roll", 3)
            self.heave_input = self.DeclareVectorInputPort("heave", 3)
            self.sway_input = self.DeclareVectorInputPort("sway", 3)
            self.torque_input = self.DeclareVectorInputPort("boom_torque", 1)
            # Feedthrough is declared, so the PID loop through boom_state is not mistaken for
            # an algebraic loop: the boom state depends on the state only.
            state = {self.xc_ticket()}
            ship = state | {
                self.roll_input.ticket(),
                self.heave_input.ticket(),
                self.sway_input.ticket(),
            }
            self.boom_state_output = self.DeclareVectorOutputPort(
                "boom_state", 2, self.CalcBoomState, prerequisites_of_calc=state
            )
            self.cable_output = self.DeclareVectorOutputPort("cable", 3, self.CalcCable)
            self.cable_state_output = self.DeclareVectorOutputPort(
                "cable_state", 2, self.CalcCableState, prerequisites_of_calc=state
            )
            self.tip_output = self.DeclareVectorOutputPort("tip", 6, self.CalcTip)
            self.cargo_position_output = self.DeclareVectorOutputPort(
                "cargo_position", 2, self.CalcCargoPosition, prerequisites_of_calc=ship
            )

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other.crane, other.reflected_inertia, converter=converter)

        def _accelerations(self, context, x):
            return boom_cargo_accelerations(
                x[0:2],
                x[2:4],
                self.roll_input.Eval(context),
                self.heave_input.Eval(context),
                self.torque_input.Eval(context)[0],
                self.numbers,
                self.sway_input.Eval(context),
            )

        def DoCalcTimeDerivatives(self, context, derivatives):
            x = context.get_continuous_state_vector().CopyToVector()
            beta_dd, theta_dd = self._accelerations(context, x)
            derivatives.get_mutable_vector().SetFromVector(
                np.array([x[2], x[3], beta_dd, theta_dd])
            )

        def CalcBoomState(self, context, output):
            x = context.get_continuous_state_vector().CopyToVector()
            output.SetFromVector(np.array([x[0], x[2]]))

        def CalcCableState(self, context, output):
            x = context.get_continuous_state_vector().CopyToVector()
            output.SetFromVector(np.array([x[1], x[3]]))

        def CalcCable(self, context, output):
            # The accelerations come from Drake's cached time derivatives.
            x = context.get_continuous_state_vector().CopyToVector()
            xd = self.EvalTimeDerivatives(context).CopyToVector()
            output.SetFromVector(np.array([x[1], x[3], xd[3]]))

        def _tip(self, context, x, with_acceleration):
            b = self.crane.boom
            beta_dd = (
                self.EvalTimeDerivatives(context).CopyToVector()[2] if with_acceleration else 0.0
            )
            return tip_motion(
                self.roll_input.Eval(context),
                self.heave_input.Eval(context),
                (x[0], x[2], beta_dd),
                b.pivot_distance,
                b.pivot_angle,
                b.length,
                self.sway_input.Eval(context),
            )

        def CalcTip(self, context, output):
            x = context.get_continuous_state_vector().CopyToVector()
            output.SetFromVector(np.array(self._tip(context, x, True)))

        def CalcCargoPosition(self, context, output):
            x = context.get_continuous_state_vector().CopyToVector()
            px, py = self._tip(context, x, False)[0:2]
            output.SetFromVector(
                np.array(cargo_position(px, py, x[1], self.crane.cargo.cable_length))
            )

    return Impl


def with_reflected_inertia(p: PlanarNumbers, inertia: float) -> PlanarNumbers:
    """The plant's numbers with a drive's inertia (a motor's rotor seen through its reduction)
    added to the boom's about the pivot."""
    return p._replace(I_O=p.I_O + inertia) if inertia else p


def holding_torque(beta, theta, crane: Crane):
    """Luff torque [N m] that gives beta'' = 0 on a still ship with boom and cargo at rest.

    From the first row of M q'' = [tau, 0] - b with beta'' = 0: tau = b_beta - M12 b_theta / M22.
    """
    _, m12, m22, b_beta, b_theta = lagrange_terms(
        (beta, theta), (0.0, 0.0), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), crane.numbers
    )
    return b_beta - m12 * b_theta / m22


BoomCargoPlant = BoomCargoPlant_[None]
