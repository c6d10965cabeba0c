"""The slewing, luffing crane with a spherical cargo pendulum and a hoist, on a ship moving in six
degrees of freedom: the three-dimensional twin of ``BoomCargoPlant`` (thesis section 6.1's "full
nonlinear equations of motion", extended to slew and hoisting as the thesis's conclusions ask).

Geometry and coordinates: ``kinematics3d`` (module docstring). Generalized coordinates
q = (sigma, beta, theta, phi_c): slew, luff, in-plane and out-of-plane cable angles. The ship's
motion at the crane's station and the cable length l(t) (the hoist, a stiff winch: ASSUMPTION,
its dynamics are not modelled) are prescribed.
"""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from cranedrake._scalar import SCALARS
from cranedrake.params.crane3d import Crane3d, Crane3dNumbers
from cranedrake.physics.frames3d import (
    ShipFrame,
    add,
    cross,
    dot,
    level_ship,
    scale,
    ship_frame,
    ship_point,
    sub,
)
from cranedrake.physics.kinematics import STILL
from cranedrake.physics.kinematics3d import (
    Y,
    boom_frame,
    boom_point,
    cable_frame,
    pivot_offset,
    swing_heading,
)
from cranedrake.physics.wind import cargo_air_force


def solve_spd(m, r):
    """x with M x = r for a symmetric positive-definite 4 x 4 M (a tuple of rows; its lower
    triangle is read), by Cholesky without pivoting, unrolled: plain arithmetic and ``np.sqrt``
    on scalars, in the order of the textbook loops (so the same bits as them), so that it runs
    on AutoDiffXd and compiled (numba) without a heap allocation."""
    c00 = np.sqrt(m[0][0])
    c10 = m[1][0] / c00
    c11 = np.sqrt(m[1][1] - c10 * c10)
    c20 = m[2][0] / c00
    c21 = (m[2][1] - c20 * c10) / c11
    c22 = np.sqrt(m[2][2] - c20 * c20 - c21 * c21)
    c30 = m[3][0] / c00
    c31 = (m[3][1] - c30 * c10) / c11
    c32 = (m[3][2] - c30 * c20 - c31 * c21) / c22
    c33 = np.sqrt(m[3][3] - c30 * c30 - c31 * c31 - c32 * c32)
    y0 = r[0] / c00
    y1 = (r[1] - c10 * y0) / c11
    y2 = (r[2] - c20 * y0 - c21 * y1) / c22
    y3 = (r[3] - c30 * y0 - c31 * y1 - c32 * y2) / c33
    x3 = y3 / c33
    x2 = (y2 - c32 * x3) / c22
    x1 = (y1 - c21 * x2 - c31 * x3) / c11
    x0 = (y0 - c10 * x1 - c20 * x2 - c30 * x3) / c00
    return (x0, x1, x2, x3)


def _boom_inertia(e, i_a, i_c, x):
    """The boom's inertia tensor applied to ``x``: I_a (e . x) e + I_c (x - (e . x) e)."""
    ex = dot(e, x)
    return add(scale(i_a * ex, e), scale(i_c, sub(x, scale(ex, e))))


def crane3d_terms(q, v, ship: ShipFrame, yaw, hoist, p: Crane3dNumbers, wind=(0.0, 0.0, 0.0)):
    """The mass matrix M (4x4, a tuple of rows) and the bias b (4) of the 3-D crane's equations
    M q'' = [tau_slew, tau_luff, 0, 0] - b, with q = (sigma, beta, theta, phi_c).

    Lagrange's equations for the rheonomic system, written for each body as the projection of
    its Newton-Euler equations on the partial velocities (d/dt dT/dq' - dT/dq = sum J^T p' for
    the bodies' momenta p, the same equations):

    * cargo, a point mass m at G = P + l u: M += m J_G^T J_G, b += J_G^T (m (a_G0 + g y) - F),
      with the linear drag of eq 5.2 on the velocity across the cable,
      F = -2 mu m (v_G - (v_G . u) u), and the air's drag in the ``wind`` (the air's velocity
      at the cargo, the crane's frame [m/s]; ``physics.wind.cargo_air_force`` with the
      numbers' k_r, k_t, k_v; none when they are 0, the thesis's cargo);
    * boom, mass m_b at its middle, inertia I_c about the axes across it and I_a about its
      own: M += m_b J_c^T J_c + J_w^T I J_w, b += J_c^T m_b (a_c0 + g y) + J_w^T (I w'_0 +
      w x I w);
    * house, inertia I_s about the slew axis a1: M_ss += I_s, b_s += I_s a1 . w'_ship (its
      weight and the other inertia terms are carried by the pedestal).

    J are the Jacobians of the positions (and angular velocities) in q, and a_0, w'_0 the
    accelerations with q'' = 0 (kinematics3d). ``ship`` is the ``ShipFrame``, ``yaw`` its yaw
    triple (for the swing plane's heading), ``hoist`` (l, l', l''), ``p`` the crane's
    ``Crane3d.numbers`` (plain floats: the function also runs compiled,
    ``cranedrake.lanes.planar``).
    """
    L, m_b, i_c, i_a, i_s = p.L, p.m_b, p.i_c, p.i_a, p.i_s
    m, mu, g = p.m, p.mu, p.g
    sigma, beta, theta, phi = q
    sigma_d, beta_d, theta_d, phi_d = v
    l, l_d, l_dd = hoist

    pivot = ship_point(ship, pivot_offset(p.d, p.phi))
    frame = boom_frame(ship, (sigma, sigma_d), (beta, beta_d))
    _, _, ac0, jc_s, jc_l = boom_point(frame, pivot, 0.5 * L)
    _, vp, ap0, jp_s, jp_l = boom_point(frame, pivot, L)
    chi = swing_heading((sigma, sigma_d, 0.0), yaw)
    cable = cable_frame((theta, phi, theta_d, phi_d), chi)
    u = cable.u
    v_g = add(vp, scale(l_d, u), scale(l, cable.u_dot))
    a_g0 = add(ap0, scale(l_dd, u), scale(2.0 * l_d, cable.u_dot), scale(l, cable.u_ddot0))
    j_g = (
        add(jp_s, scale(l, cable.du_sigma)),
        jp_l,
        scale(l, cable.du_theta),
        scale(l, cable.du_phi),
    )
    v_perp = sub(v_g, scale(dot(v_g, u), u))
    # m (a_G0 + g y) - F, the cargo's force balance at q'' = 0.
    f_g = add(scale(m, a_g0), scale(m * g, Y), scale(2.0 * mu * m, v_perp))
    if p.k_r != 0.0 or p.k_t != 0.0 or p.k_v != 0.0:
        f_g = sub(f_g, cargo_air_force(wind, v_g, chi[0], p.k_r, p.k_t, p.k_v))

    # The boom's rigid-body terms.
    e, w = frame.e, frame.omega
    j_w = (frame.a1, frame.a2)
    j_c = (jc_s, jc_l)
    f_c = add(scale(m_b, ac0), scale(m_b * g, Y))
    torque0 = add(
        _boom_inertia(e, i_a, i_c, frame.omega_dot0), cross(w, _boom_inertia(e, i_a, i_c, w))
    )
    iw0, iw1 = _boom_inertia(e, i_a, i_c, j_w[0]), _boom_inertia(e, i_a, i_c, j_w[1])

    # The lower triangle (the solver's), then mirrored: M is symmetric.
    m00 = m * dot(j_g[0], j_g[0]) + m_b * dot(j_c[0], j_c[0]) + dot(j_w[0], iw0) + i_s
    m10 = m * dot(j_g[1], j_g[0]) + m_b * dot(j_c[1], j_c[0]) + dot(j_w[1], iw0)
    m11 = m * dot(j_g[1], j_g[1]) + m_b * dot(j_c[1], j_c[1]) + dot(j_w[1], iw1)
    m20, m21, m22 = m * dot(j_g[2], j_g[0]), m * dot(j_g[2], j_g[1]), m * dot(j_g[2], j_g[2])
    m30, m31 = m * dot(j_g[3], j_g[0]), m * dot(j_g[3], j_g[1])
    m32, m33 = m * dot(j_g[3], j_g[2]), m * dot(j_g[3], j_g[3])
    mass = ((m00, m10, m20, m30), (m10, m11, m21, m31), (m20, m21, m22, m32), (m30, m31, m32, m33))
    bias = (
        dot(j_g[0], f_g)
        + dot(j_c[0], f_c)
        + dot(j_w[0], torque0)
        + i_s * dot(frame.a1, ship.omega_dot),
        dot(j_g[1], f_g) + dot(j_c[1], f_c) + dot(j_w[1], torque0),
        dot(j_g[2], f_g),
        dot(j_g[3], f_g),
    )
    return mass, bias


def crane3d_accelerations(
    q, v, motion, hoist, slew_torque, luff_torque, p: Crane3dNumbers, wind=(0.0, 0.0, 0.0)
):
    """(sigma'', beta'', theta'', phi_c'') of the 3-D crane (``crane3d_terms``).

    ``motion`` is the ship's (surge, sway, heave, roll, pitch, yaw) at the crane's station, each
    a [value, rate, acceleration] triple in the crane's convention; ``hoist`` (l, l', l'');
    ``p`` the crane's ``Crane3d.numbers``; ``wind`` the air's velocity at the cargo [m/s].
    """
    ship = ship_frame_of(motion)
    return crane3d_accelerations_in(q, v, ship, motion[5], hoist, slew_torque, luff_torque, p, wind)


def crane3d_accelerations_in(
    q, v, ship: ShipFrame, yaw, hoist, slew_torque, luff_torque, p: Crane3dNumbers, wind
):
    """``crane3d_accelerations`` in a ship frame already built (``frames3d.ship_frame``): the
    lanes build each stage's frame once for the laws and the plant."""
    return accelerations_from_terms(
        crane3d_terms(q, v, ship, yaw, hoist, p, wind), slew_torque, luff_torque
    )


def accelerations_from_terms(terms, slew_torque, luff_torque):
    """q'' from M q'' = [tau_slew, tau_luff, 0, 0] - b, with ``terms`` = (M, b) of
    ``crane3d_terms`` (the lanes solve twice with one (M, b) at a sample instant: the held and
    the released law see the same state)."""
    mass, bias = terms
    return solve_spd(mass, (slew_torque - bias[0], luff_torque - bias[1], -bias[2], -bias[3]))


def holding_torques_3d(crane: Crane3d, slew, luff, l=None):
    """(tau_slew, tau_luff) [N m] that hold the boom still on a still ship with the cargo
    hanging at rest below the tip: tau = b_boom - M_bc M_cc^-1 b_cargo (the cargo's rows at
    rest are zero, so tau = b_boom)."""
    l = crane.crane.cargo.cable_length if l is None else l
    _, bias = crane3d_terms(
        (slew, luff, 0.0, 0.0),
        (0.0, 0.0, 0.0, 0.0),
        level_ship(),
        STILL,
        (l, 0.0, 0.0),
        crane.numbers,
    )
    return bias[0], bias[1]


def effective_inertias(crane: Crane3d, slew=None, luff=None):
    """The inertias the slew and luff torques see with the cargo hanging free at rest [kg m^2]:
    the Schur complements M_bb - M_bc M_cc^-1 M_cb of the mass matrix, per axis (diagonal)."""
    slew = crane.slew_angle if slew is None else slew
    luff = crane.crane.boom.luff_angle if luff is None else luff
    mass, _ = crane3d_terms(
        (slew, luff, 0.0, 0.0),
        (0.0,) * 4,
        level_ship(),
        STILL,
        (crane.crane.cargo.cable_length, 0.0, 0.0),
        crane.numbers,
    )
    m = np.array([[float(x) for x in row] for row in mass])
    schur = m[:2, :2] - m[:2, 2:] @ np.linalg.solve(m[2:, 2:], m[2:, :2])
    return float(schur[0, 0]), float(schur[1, 1])


def ship_frame_of(motion) -> ShipFrame:
    """The ``ShipFrame`` of the ship's motion in ``SHIP_PORTS`` order (surge, sway, heave,
    roll, pitch, yaw triples)."""
    surge, sway, heave, roll, pitch, yaw = motion
    return ship_frame(roll, pitch, yaw, surge, sway, heave)


def _boom_tip(x, ship: ShipFrame, crane: Crane3d):
    b = crane.crane.boom
    pivot = ship_point(ship, pivot_offset(b.pivot_distance, b.pivot_angle))
    frame = boom_frame(ship, (x[0], x[4]), (x[1], x[5]))
    return boom_point(frame, pivot, b.length)


def tip_state_3d(x, ship: ShipFrame, crane: Crane3d):
    """The tip's [r_P, v_P] (6) at the plant's state x = [q, q'] (8) on the ship ``ship``."""
    r, v, _, _, _ = _boom_tip(x, ship, crane)
    return tuple(r) + tuple(v)


def cargo_position_3d(x, ship: ShipFrame, yaw, l, crane: Crane3d):
    """The cargo's position r_G = r_P + l u at the plant's state x, on the ship ``ship`` of
    yaw triple ``yaw``, the cable ``l`` long."""
    r = _boom_tip(x, ship, crane)[0]
    chi = swing_heading((x[0], x[4], 0.0), yaw)
    return add(r, scale(l, cable_frame((x[2], x[3], x[6], x[7]), chi).u))


def float_kernel(name: str):
    """The double-precision path of the 3-D LeafSystems: the function ``name`` of
    ``cranedrake.lanes.leaf_kernels``, the same physics compiled by numba (as the lanes run
    it), or None without numba (then the Python functions run, as for AutoDiffXd)."""
    from cranedrake.lanes import leaf_kernels

    return getattr(leaf_kernels, name) if leaf_kernels.HAVE_NUMBA else None


#: Input ports of the 3-D plant that carry the ship's motion, in ``crane3d_accelerations``'s order.
SHIP_PORTS = ("surge", "sway", "heave", "roll", "pitch", "yaw")
#: Their units (each port [value, rate, acceleration]: these, per s, per s^2).
SHIP_UNITS = {"surge": "m", "sway": "m", "heave": "m", "roll": "rad", "pitch": "rad", "yaw": "rad"}


@TemplateSystem.define("Crane3dPlant_", T_list=SCALARS)
def Crane3dPlant_(T):
    class Impl(LeafSystem_[T]):
        """Four-degree-of-freedom slewing crane (``crane3d_accelerations``).

        Input ports: ``surge``, ``sway``, ``heave``, ``roll``, ``pitch``, ``yaw`` (each
        [value, rate, acceleration], the ship's motion at the crane's station in the crane's
        convention), ``hoist`` [l, l', l''] (cable length), ``slew_torque`` [tau_s] and
        ``luff_torque`` [tau_l] (N m, about the slew axis, positive slewing toward the bow,
        and the luff axis, positive raising the boom), ``wind`` [w_x, w_y, w_z] (the air's
        velocity at the cargo, the crane's frame [m/s]; unconnected, still air: the crane's
        ``params.Crane3d.drag`` makes it act).
        State: [sigma, beta, theta, phi_c, sigma', beta', theta', phi_c'].
        Output ports: ``slew_state`` [sigma, sigma'], ``boom_state`` [beta, beta'] (for the
        servos), ``cable`` [theta, theta', theta''] (in-plane, as the planar plant's),
        ``cable_out_of_plane`` [phi_c, phi_c', phi_c''], ``tip`` [r_P, v_P] (6),
        ``cargo_position`` [x, y, z].
        """

        def _construct(self, crane: Crane3d, converter=None):
            LeafSystem_[T].__init__(self, converter)
            if not isinstance(crane, Crane3d):
                raise TypeError(f"crane must be a Crane3d; got {type(crane).__name__}")
            self.crane = crane
            self.numbers = crane.numbers
            self._kernel = float_kernel("crane3d_derivatives") if T is float else None
            self.DeclareContinuousState(4, 4, 0)
            self.ship_inputs = [self.DeclareVectorInputPort(n, 3) for n in SHIP_PORTS]
            (
                self.surge_input,
                self.sway_input,
                self.heave_input,
                self.roll_input,
                self.pitch_input,
                self.yaw_input,
            ) = self.ship_inputs
            self.hoist_input = self.DeclareVectorInputPort("hoist", 3)
            self.slew_torque_input = self.DeclareVectorInputPort("slew_torque", 1)
            self.luff_torque_input = self.DeclareVectorInputPort("luff_torque", 1)
            self.wind_input = self.DeclareVectorInputPort("wind", 3)  # last: older indices hold
            state = {self.xc_ticket()}
            kinematic = state | {p.ticket() for p in self.ship_inputs} | {self.hoist_input.ticket()}
            self.slew_state_output = self.DeclareVectorOutputPort(
                "slew_state", 2, self.CalcSlewState, prerequisites_of_calc=state
            )
            self.boom_state_output = self.DeclareVectorOutputPort(
                "boom_state", 2, self.CalcBoomState, prerequisites_of_calc=state
            )
            self.cable_output = self.DeclareVectorOutputPort("cable", 3, self.CalcCable)
            self.cable_out_of_plane_output = self.DeclareVectorOutputPort(
                "cable_out_of_plane", 3, self.CalcCableOutOfPlane
            )
            self.tip_output = self.DeclareVectorOutputPort(
                "tip", 6, self.CalcTip, prerequisites_of_calc=kinematic
            )
            self.cargo_position_output = self.DeclareVectorOutputPort(
                "cargo_position", 3, self.CalcCargoPosition, prerequisites_of_calc=kinematic
            )

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other.crane, converter=converter)

        def _motion(self, context):
            return [p.Eval(context) for p in self.ship_inputs]

        def DoCalcTimeDerivatives(self, context, derivatives):
            x = context.get_continuous_state_vector().CopyToVector()
            still = not self.wind_input.HasValue(context)
            wind = np.zeros(3) if still else self.wind_input.Eval(context)
            args = (
                self.hoist_input.Eval(context),
                self.slew_torque_input.Eval(context)[0],
                self.luff_torque_input.Eval(context)[0],
                self.numbers,
                wind,
            )
            if self._kernel is not None:  # doubles: the same function compiled
                qdd = self._kernel(x, np.concatenate(self._motion(context)), *args)
            else:
                qdd = crane3d_accelerations(x[0:4], x[4:8], self._motion(context), *args)
            derivatives.get_mutable_vector().SetFromVector(np.concatenate([x[4:8], qdd]))

        def _x(self, context):
            return context.get_continuous_state_vector().CopyToVector()

        def CalcSlewState(self, context, output):
            x = self._x(context)
            output.SetFromVector(np.array([x[0], x[4]]))

        def CalcBoomState(self, context, output):
            x = self._x(context)
            output.SetFromVector(np.array([x[1], x[5]]))

        def CalcCable(self, context, output):
            x, xd = self._x(context), self.EvalTimeDerivatives(context).CopyToVector()
            output.SetFromVector(np.array([x[2], x[6], xd[6]]))

        def CalcCableOutOfPlane(self, context, output):
            x, xd = self._x(context), self.EvalTimeDerivatives(context).CopyToVector()
            output.SetFromVector(np.array([x[3], x[7], xd[7]]))

        def CalcTip(self, context, output):
            x, motion = self._x(context), self._motion(context)
            output.SetFromVector(np.array(tip_state_3d(x, ship_frame_of(motion), self.crane)))

        def CalcCargoPosition(self, context, output):
            x, motion = self._x(context), self._motion(context)
            l = self.hoist_input.Eval(context)[0]
            position = cargo_position_3d(x, ship_frame_of(motion), motion[5], l, self.crane)
            output.SetFromVector(np.array(position))

        def cable_angle(self, context):
            """theta from the state alone (the ``cable`` port would evaluate the dynamics)."""
            return context.get_continuous_state_vector()[2]

        def set_state(self, context, q, v=(0.0, 0.0, 0.0, 0.0)):
            """Set q = (sigma, beta, theta, phi_c) and their rates in this system's context."""
            context.get_mutable_continuous_state_vector().SetFromVector(
                np.concatenate([np.asarray(q, dtype=float), np.asarray(v, dtype=float)])
            )

    return Impl


Crane3dPlant = Crane3dPlant_[None]
