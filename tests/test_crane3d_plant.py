"""The 3-D crane plant: Drake MultibodyPlant inverse dynamics (built independently), the planar
plant as its special case, the kinematics against symbolic differentiation, AutoDiff."""

import numpy as np
import pytest
from pydrake.autodiffutils import AutoDiffXd, InitializeAutoDiff

from cranedrake import params
from cranedrake.builders.crane3d_multibody import (
    inverse_dynamics_error,
    random_case,
    symbolic_cargo_motion,
)
from cranedrake.params.crane3d import Crane3d, Slew
from cranedrake.physics.frames3d import add, scale, ship_frame, ship_point
from cranedrake.physics.kinematics3d import boom_frame, boom_point, cable_frame, pivot_offset
from cranedrake.systems import boom_cargo_accelerations
from cranedrake.systems.crane3d_plant import Crane3dPlant, crane3d_accelerations

STILL = (0.0, 0.0, 0.0)


def _crane3d(preset=params.tacs1, mu=0.0, axial=0.0, house=4.0e5):
    c = preset()
    c = params.Crane(c.boom, params.Cargo(c.cargo.cable_length, mu, c.cargo.mass), c.pid)
    return Crane3d(c, Slew(house, params.PidGains(0.0, 0.0, 0.0), boom_axial_inertia=axial))


@pytest.mark.parametrize("preset", [params.tacs1, params.scale_model])
@pytest.mark.parametrize("mu", [0.0, 0.3])
def test_matches_multibody_inverse_dynamics(preset, mu):
    """For random ship motions (six degrees of freedom), states, hoisting and torques, the
    plant's accelerations, put into an independently built MultibodyPlant, give back the slew
    and luff torques and zero torque on the cargo's two hinges (``crane3d_multibody``), with
    and without the drag of eq 5.2, and with a boom that has inertia about its own axis."""
    crane = _crane3d(preset, mu, axial=0.01 * preset().boom.inertia)
    assert inverse_dynamics_error(crane) < 1e-9


def test_planar_plant_is_the_special_case():
    """Slew at 0, no pitch, yaw or surge, phi_c = phi_c' = 0, constant l: the luff and in-plane
    accelerations are the planar BoomCargoPlant's, and nothing moves out of the plane."""
    crane = _crane3d(mu=0.2)
    c = crane.crane
    rng = np.random.default_rng(1)
    for _ in range(20):
        roll = tuple(rng.uniform(-1, 1, 3) * [0.1, 0.2, 0.3])
        heave, sway = tuple(rng.uniform(-1, 1, 3)), tuple(rng.uniform(-1, 1, 3) * 0.5)
        beta, theta = rng.uniform(0.2, 1.2), rng.uniform(-1, 1)
        beta_d, theta_d = rng.uniform(-0.5, 0.5, 2)
        tau = rng.uniform(-1, 1) * 1e7
        planar = boom_cargo_accelerations(
            (beta, theta), (beta_d, theta_d), roll, heave, tau, c.numbers, sway
        )
        full = crane3d_accelerations(
            (0.0, beta, theta, 0.0),
            (0.0, beta_d, theta_d, 0.0),
            (STILL, sway, heave, roll, STILL, STILL),
            (c.cargo.cable_length, 0.0, 0.0),
            0.0,
            tau,
            crane.numbers,
        )
        assert full[1] == pytest.approx(planar[0], rel=1e-13, abs=1e-13)
        assert full[2] == pytest.approx(planar[1], rel=1e-13, abs=1e-13)
        assert full[0] == 0.0 and full[3] == 0.0


def test_rates_and_accelerations_match_symbolic_differentiation():
    """The hand-written cargo velocity and acceleration (kinematics3d's frames) against the
    symbolic derivatives of the position-level kinematics."""
    crane = _crane3d()
    b = crane.crane.boom
    rng = np.random.default_rng(4)
    for _ in range(5):
        motion, q, v, hoist, _ = random_case(rng, crane)
        qdd = tuple(rng.uniform(-1, 1, 4))
        surge, sway, heave, roll, pitch, yaw = motion
        q_all = [m[0] for m in motion] + list(q) + [hoist[0]]
        v_all = [m[1] for m in motion] + list(v) + [hoist[1]]
        a_all = [m[2] for m in motion] + list(qdd) + [hoist[2]]
        with np.errstate(invalid="ignore"):
            v_ref, a_ref, r_ref = symbolic_cargo_motion(crane, q_all, v_all, a_all)
        ship = ship_frame(roll, pitch, yaw, surge, sway, heave)
        pivot = ship_point(ship, pivot_offset(b.pivot_distance, b.pivot_angle))
        frame = boom_frame(ship, (q[0], v[0]), (q[1], v[1]))
        r, vp, ap0, j_s, j_l = boom_point(frame, pivot, b.length)
        chi = (q[0] - yaw[0], v[0] - yaw[1], -yaw[2])
        cable = cable_frame((q[2], q[3], v[2], v[3]), chi)
        l, l_d, l_dd = hoist
        v_g = add(vp, scale(l_d, cable.u), scale(l, cable.u_dot))
        a_g = add(
            add(ap0, scale(l_dd, cable.u), scale(2 * l_d, cable.u_dot), scale(l, cable.u_ddot0)),
            scale(qdd[0], add(j_s, scale(l, cable.du_sigma))),
            scale(qdd[1], j_l),
            scale(qdd[2] * l, cable.du_theta),
            scale(qdd[3] * l, cable.du_phi),
        )
        assert np.allclose(add(r, scale(l, cable.u)), r_ref, atol=1e-12)
        assert np.allclose(v_g, v_ref, atol=1e-12)
        assert np.allclose(a_g, a_ref, atol=1e-11)


def test_autodiff_derivatives_match_finite_differences():
    """The plant converts to AutoDiffXd, and the Jacobian of its derivatives (what Linearize
    uses) matches central differences."""
    crane = params.tacs1_3d(slew_angle=0.5)
    plant = Crane3dPlant(crane)
    ad = plant.ToAutoDiffXd()
    rng = np.random.default_rng(2)
    x0 = np.concatenate([[0.5, 0.6, 0.1, -0.05], rng.uniform(-0.1, 0.1, 4)])
    inputs = [rng.uniform(-1, 1, 3) * 0.05 for _ in range(6)] + [
        np.array([crane.cargo.cable_length, 0.2, 0.01]),
        np.array([1e5]),
        np.array([8e6]),
    ]

    def derivatives(system, x, scalar):
        context = system.CreateDefaultContext()
        context.SetContinuousState(x)
        for port, value in zip(range(system.num_input_ports()), inputs):
            system.get_input_port(port).FixValue(context, value.astype(scalar))
        return system.EvalTimeDerivatives(context).CopyToVector()

    jac = np.array(
        [
            [d.derivatives()[j] for j in range(8)]
            for d in derivatives(ad, InitializeAutoDiff(x0).ravel(), AutoDiffXd)
        ]
    )
    eps = 1e-6
    numeric = np.column_stack(
        [
            (derivatives(plant, x0 + eps * e, float) - derivatives(plant, x0 - eps * e, float))
            / (2 * eps)
            for e in np.eye(8)
        ]
    )
    assert np.allclose(jac, numeric, rtol=1e-5, atol=1e-6)
