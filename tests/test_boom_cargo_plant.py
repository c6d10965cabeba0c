"""The coupled boom-cargo plant: Drake MultibodyPlant inverse dynamics, energy, eq 5.3, AutoDiff."""

import numpy as np
import pytest
from pydrake.math import RigidTransform
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import (
    FixedOffsetFrame,
    JacobianWrtVariable,
    MultibodyForces,
    PrismaticJoint,
    RevoluteJoint,
    RotationalInertia,
    SpatialInertia,
    UnitInertia,
)
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, Linearize

from cranedrake import params
from cranedrake.physics.kinematics import tip_motion
from cranedrake.systems import (
    BoomCargoPlant,
    boom_cargo_accelerations,
    cargo_angular_acceleration,
    holding_torque,
)


def _mbp_crane(crane):
    """The same crane as a MultibodyPlant in the x-z plane (z up), joints about -y so that a
    positive angle turns x toward z (counter-clockwise, as in cranedrake)."""
    b, c = crane.boom, crane.cargo
    plant = MultibodyPlant(0.0)
    plant.mutable_gravity_field().set_gravity_vector([0.0, 0.0, -c.gravity])
    axis = np.array([0.0, -1.0, 0.0])
    tiny = UnitInertia(1e-3, 1e-3, 1e-3)
    sway_carrier = plant.AddRigidBody("sway_carrier", SpatialInertia(1.0, np.zeros(3), tiny))
    carrier = plant.AddRigidBody("heave_carrier", SpatialInertia(1.0, np.zeros(3), tiny))
    ship = plant.AddRigidBody("ship", SpatialInertia(1.0, np.zeros(3), tiny))
    boom = plant.AddRigidBody(
        "boom",
        SpatialInertia.MakeFromCentralInertia(
            b.mass,
            [b.length / 2, 0.0, 0.0],
            RotationalInertia(1e-6 * b.inertia, b.inertia, b.inertia),
        ),
    )
    cargo = plant.AddRigidBody(
        "cargo",
        SpatialInertia(
            c.mass, [0.0, 0.0, -c.cable_length], UnitInertia.PointMass([0.0, 0.0, -c.cable_length])
        ),
    )
    sway = plant.AddJoint(
        PrismaticJoint("sway", plant.world_frame(), sway_carrier.body_frame(), [1.0, 0.0, 0.0])
    )
    heave = plant.AddJoint(
        PrismaticJoint("heave", sway_carrier.body_frame(), carrier.body_frame(), [0.0, 0.0, 1.0])
    )
    roll = plant.AddJoint(RevoluteJoint("roll", carrier.body_frame(), ship.body_frame(), axis))
    pivot = plant.AddFrame(
        FixedOffsetFrame(
            "pivot",
            ship.body_frame(),
            RigidTransform(
                [
                    b.pivot_distance * np.cos(b.pivot_angle),
                    0.0,
                    b.pivot_distance * np.sin(b.pivot_angle),
                ]
            ),
        )
    )
    luff = plant.AddJoint(RevoluteJoint("luff", pivot, boom.body_frame(), axis))
    tip = plant.AddFrame(
        FixedOffsetFrame("tip", boom.body_frame(), RigidTransform([b.length, 0.0, 0.0]))
    )
    swing = plant.AddJoint(RevoluteJoint("swing", tip, cargo.body_frame(), axis))
    plant.Finalize()
    return plant, (sway, heave, roll, luff, swing)


@pytest.mark.parametrize("preset", [params.tacs1, params.scale_model])
@pytest.mark.parametrize("mu", [0.0, 0.3])
def test_matches_multibody_inverse_dynamics(preset, mu):
    """Drake's MultibodyPlant, built independently, with the ship's motion as prescribed
    joints. With mu > 0 the linear drag of eq 5.2, F = -2 mu m (v_G . n) n (n normal to the
    cable in the plane), is applied to the cargo as an external force through MBP's own
    Jacobian and velocities, so the plant's drag terms are checked too."""
    crane = preset()
    crane = params.Crane(
        crane.boom, params.Cargo(crane.cargo.cable_length, mu, crane.cargo.mass), crane.pid
    )
    plant, (sway, heave, roll, luff, swing) = _mbp_crane(crane)
    context = plant.CreateDefaultContext()
    cargo_frame = plant.GetBodyByName("cargo").body_frame()
    tip_frame = plant.GetFrameByName("tip")
    l = crane.cargo.cable_length
    p_cargo = np.array([0.0, 0.0, -l])
    rng = np.random.default_rng(3)
    worst = 0.0
    for _ in range(20):
        r = rng.uniform(-1, 1, 3) * [0.1, 0.2, 0.3]  # roll, rate, acceleration
        h = rng.uniform(-1, 1, 3) * [1.0, 1.0, 1.0]
        sw = rng.uniform(-1, 1, 3) * [0.5, 0.5, 0.5]
        beta, theta = rng.uniform(0.2, 1.2), rng.uniform(-1.0, 1.0)
        beta_d, theta_d = rng.uniform(-0.5, 0.5, 2)
        tau = rng.uniform(-1, 1) * holding_torque(beta, 0.0, crane) * 2
        beta_dd, theta_dd = boom_cargo_accelerations(
            (beta, theta), (beta_d, theta_d), r, h, tau, crane.numbers, sw
        )
        # MBP coordinates: the swing joint angle is relative to the boom.
        q = {sway: sw[0], heave: h[0], roll: r[0], luff: beta, swing: theta - r[0] - beta}
        v = {sway: sw[1], heave: h[1], roll: r[1], luff: beta_d, swing: theta_d - r[1] - beta_d}
        a = {sway: sw[2], heave: h[2], roll: r[2], luff: beta_dd, swing: theta_dd - r[2] - beta_dd}
        qv, vv, vdot = (
            np.zeros(plant.num_positions()),
            np.zeros(plant.num_velocities()),
            np.zeros(plant.num_velocities()),
        )
        for joint in q:
            qv[joint.position_start()] = q[joint]
            vv[joint.velocity_start()] = v[joint]
            vdot[joint.velocity_start()] = a[joint]
        plant.SetPositions(context, qv)
        plant.SetVelocities(context, vv)
        forces = MultibodyForces(plant)
        plant.CalcForceElementsContribution(context, forces)
        world = plant.world_frame()
        J = plant.CalcJacobianTranslationalVelocity(
            context, JacobianWrtVariable.kV, cargo_frame, p_cargo, world, world
        )
        v_g = J @ vv
        u = (
            plant.CalcPointsPositions(context, cargo_frame, p_cargo, world)[:, 0]
            - plant.CalcPointsPositions(context, tip_frame, np.zeros(3), world)[:, 0]
        ) / l
        n = np.array([-u[2], 0.0, u[0]])  # u = (sin theta, -cos theta) in x-z; n = (cos, sin)
        drag = -2.0 * mu * crane.cargo.mass * (v_g @ n) * n
        forces.mutable_generalized_forces()[:] += J.T @ drag
        generalized = plant.CalcInverseDynamics(context, vdot, forces)
        scale = max(abs(tau), 1.0)
        worst = max(
            worst,
            abs(generalized[luff.velocity_start()] - tau) / scale,
            abs(generalized[swing.velocity_start()]) / scale,
        )
    assert worst < 1e-10


def test_cargo_row_is_eq_5_3_with_drag():
    crane = params.scale_model()
    rng = np.random.default_rng(7)
    for _ in range(10):
        r, h = rng.uniform(-0.2, 0.2, 3), rng.uniform(-0.1, 0.1, 3)
        q, v = (rng.uniform(0.3, 1.0), rng.uniform(-0.8, 0.8)), rng.uniform(-1, 1, 2)
        beta_dd, theta_dd = boom_cargo_accelerations(q, v, r, h, 3.0, crane.numbers)
        b = crane.boom
        tip = tip_motion(r, h, (q[0], v[0], beta_dd), b.pivot_distance, b.pivot_angle, b.length)
        c = crane.cargo
        expected = cargo_angular_acceleration(
            q[1], v[1], tip[2:4], tip[4:6], c.cable_length, c.damping, c.gravity
        )
        assert theta_dd == pytest.approx(expected, rel=1e-12, abs=1e-12)


def test_energy_conserved_with_free_boom_on_still_ship():
    """Zero torque, no drag, still ship: the boom and cargo form a double pendulum."""
    base = params.scale_model()
    crane = params.Crane(
        base.boom, params.Cargo(base.cargo.cable_length, 0.0, base.cargo.mass), base.pid
    )
    builder = DiagramBuilder()
    plant = builder.AddSystem(BoomCargoPlant(crane))
    still = builder.AddSystem(ConstantVectorSource(np.zeros(3)))
    builder.Connect(still.get_output_port(), plant.roll_input)
    builder.Connect(still.get_output_port(), plant.heave_input)
    builder.Connect(still.get_output_port(), plant.sway_input)
    zero = builder.AddSystem(ConstantVectorSource(np.zeros(1)))
    builder.Connect(zero.get_output_port(), plant.torque_input)
    diagram = builder.Build()
    sim = Simulator(diagram)
    sim.get_mutable_integrator().set_target_accuracy(1e-9)
    ctx = plant.GetMyMutableContextFromRoot(sim.get_mutable_context())
    plant.set_state(ctx, 0.8, 0.4, 0.0, 0.0)

    def energy():
        beta, theta, bd, td = ctx.get_continuous_state_vector().CopyToVector()
        b, c = crane.boom, crane.cargo
        d, phi, L, l = b.pivot_distance, b.pivot_angle, b.length, c.cable_length
        px, py, vx, vy, _, _ = tip_motion((0, 0, 0), (0, 0, 0), (beta, bd, 0), d, phi, L)
        gx, gy = vx + l * td * np.cos(theta), vy + l * td * np.sin(theta)
        y_g = py - l * np.cos(theta)
        y_c = d * np.sin(phi) + L / 2 * np.sin(beta)
        return (
            0.5 * b.inertia_about_pivot * bd**2
            + 0.5 * c.mass * (gx**2 + gy**2)
            + c.gravity * (b.mass * y_c + c.mass * y_g)
        )

    e0 = energy()
    swing = abs(
        e0
        - (
            crane.cargo.gravity
            * (crane.boom.mass + crane.cargo.mass)
            * (
                crane.boom.pivot_distance * np.sin(crane.boom.pivot_angle)
                - crane.boom.length
                - crane.cargo.cable_length
            )
        )
    )
    sim.AdvanceTo(10.0)
    assert abs(energy() - e0) / swing < 1e-6
    # The boom did move: this is not a trivial rest state.
    assert abs(ctx.get_continuous_state_vector()[0] - 0.8) > 0.1


def test_holding_torque_keeps_boom_still():
    crane = params.tacs1()
    tau = holding_torque(crane.boom.luff_angle, 0.0, crane)
    beta_dd, theta_dd = boom_cargo_accelerations(
        (crane.boom.luff_angle, 0.0), (0, 0), (0, 0, 0), (0, 0, 0), tau, crane.numbers
    )
    # beta'' = 0 to round-off: relative to tau / I_eff, the acceleration a 1 N m error makes.
    assert abs(beta_dd) * crane.effective_boom_inertia / tau < 1e-13
    assert abs(theta_dd) < 1e-13
    b, c = crane.boom, crane.cargo
    static = c.gravity * np.cos(b.luff_angle) * (b.mass * b.length / 2 + c.mass * b.length)
    assert tau == pytest.approx(static, rel=1e-12)


def test_autodiff_linearization_matches_finite_differences():
    crane = params.scale_model()
    plant = BoomCargoPlant(crane)
    assert plant.ToAutoDiffXd() is not None
    ctx = plant.CreateDefaultContext()
    x0 = np.array([crane.boom.luff_angle, 0.1, 0.05, -0.2])
    u0 = np.array([holding_torque(crane.boom.luff_angle, 0.0, crane)])
    roll, heave = np.array([0.01, 0.02, -0.03]), np.array([0.005, 0.0, 0.1])
    ctx.SetContinuousState(x0)
    plant.roll_input.FixValue(ctx, roll)
    plant.heave_input.FixValue(ctx, heave)
    plant.sway_input.FixValue(ctx, np.zeros(3))
    plant.torque_input.FixValue(ctx, u0)
    lin = Linearize(
        plant,
        ctx,
        input_port_index=plant.torque_input.get_index(),
        output_port_index=plant.boom_state_output.get_index(),
        equilibrium_check_tolerance=np.inf,
    )

    def f(x, u):
        bdd, tdd = boom_cargo_accelerations(x[0:2], x[2:4], roll, heave, u[0], crane.numbers)
        return np.array([x[2], x[3], bdd, tdd])

    eps = 1e-6
    A = np.column_stack(
        [(f(x0 + eps * e, u0) - f(x0 - eps * e, u0)) / (2 * eps) for e in np.eye(4)]
    )
    B = (f(x0, u0 + eps) - f(x0, u0 - eps)) / (2 * eps)
    np.testing.assert_allclose(lin.A(), A, rtol=1e-6, atol=1e-6 * np.abs(A).max())
    np.testing.assert_allclose(lin.B()[:, 0], B, rtol=1e-6, atol=1e-9 * np.abs(B).max())
    # At theta = 0 the torque accelerates the boom by 1 / (I_O + m L^2 cos^2 beta).
    lin0_ctx = plant.CreateDefaultContext()
    plant.set_state(lin0_ctx, crane.boom.luff_angle, 0.0)
    for port in (plant.roll_input, plant.heave_input, plant.sway_input):
        port.FixValue(lin0_ctx, np.zeros(3))
    plant.torque_input.FixValue(lin0_ctx, u0)
    lin0 = Linearize(
        plant,
        lin0_ctx,
        input_port_index=plant.torque_input.get_index(),
        output_port_index=plant.boom_state_output.get_index(),
    )
    assert lin0.B()[2, 0] == pytest.approx(1.0 / crane.effective_boom_inertia, rel=1e-12)
