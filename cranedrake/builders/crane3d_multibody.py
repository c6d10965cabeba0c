"""An independent model of the 3-D crane in Drake's MultibodyPlant, and the inverse-dynamics
cross-check of ``systems.crane3d_plant`` against it (used by the tests and by ``reproduce``).

The MultibodyPlant is built from joints, not from cranedrake's equations: the ship on three
prismatic and three revolute joints, the slew and luff joints, and the cargo hanging from the
tip on two hinges (about the tip frame's z, then x) and a prismatic cable. Its coordinates for
the cargo differ from the plant's (the hinges turn with the boom), so the comparison goes
through the cargo's velocity and acceleration, which come from symbolic differentiation of the
position-level kinematics only (``kinematics3d``'s rotations and directions), not from the
plant's hand-written rates and accelerations.
"""

from __future__ import annotations

import numpy as np
from pydrake import symbolic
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

from cranedrake.params.crane3d import Crane3d
from cranedrake.physics import frames3d as f3
from cranedrake.physics import kinematics3d as k3
from cranedrake.systems.crane3d_plant import crane3d_accelerations, holding_torques_3d


def multibody_crane3d(crane3d: Crane3d):
    """The crane as a MultibodyPlant, y up: the ship on three prismatic and three revolute joints
    (R = R_y(-yaw) R_x(pitch) R_z(alpha)), the slew and luff joints, and the cargo hanging from
    the tip on two revolute joints (about the tip frame's z, then x) and a prismatic cable along
    -y."""
    b, c = crane3d.crane.boom, crane3d.crane.cargo
    i_s = crane3d.slew.house_inertia
    plant = MultibodyPlant(0.0)
    plant.mutable_gravity_field().set_gravity_vector([0.0, -c.gravity, 0.0])
    tiny = SpatialInertia(1.0, np.zeros(3), UnitInertia(1e-3, 1e-3, 1e-3))
    joints = {}
    parent = plant.world_frame()
    for name, kind, axis in [
        ("x", PrismaticJoint, [1, 0, 0]),
        ("y", PrismaticJoint, [0, 1, 0]),
        ("z", PrismaticJoint, [0, 0, 1]),
        ("yaw", RevoluteJoint, [0, 1, 0]),
        ("pitch", RevoluteJoint, [1, 0, 0]),
        ("roll", RevoluteJoint, [0, 0, 1]),
    ]:
        body = plant.AddRigidBody(f"ship_{name}", tiny)
        joints[name] = plant.AddJoint(kind(name, parent, body.body_frame(), np.array(axis, float)))
        parent = body.body_frame()
    pivot = plant.AddFrame(
        FixedOffsetFrame(
            "pivot",
            parent,
            RigidTransform(
                [
                    b.pivot_distance * np.cos(b.pivot_angle),
                    b.pivot_distance * np.sin(b.pivot_angle),
                    0.0,
                ]
            ),
        )
    )
    house = plant.AddRigidBody(
        "house",
        SpatialInertia.MakeFromCentralInertia(
            1.0, np.zeros(3), RotationalInertia(0.5 * i_s, i_s, 0.5 * i_s)
        ),
    )  # symmetric about y
    joints["slew"] = plant.AddJoint(RevoluteJoint("slew", pivot, house.body_frame(), [0, 1, 0]))
    boom = plant.AddRigidBody(
        "boom",
        SpatialInertia.MakeFromCentralInertia(
            b.mass,
            [b.length / 2, 0.0, 0.0],
            RotationalInertia(crane3d.slew.boom_axial_inertia, b.inertia, b.inertia),
        ),
    )
    joints["luff"] = plant.AddJoint(
        RevoluteJoint("luff", house.body_frame(), boom.body_frame(), [0, 0, 1])
    )
    tip = plant.AddFrame(
        FixedOffsetFrame("tip", boom.body_frame(), RigidTransform([b.length, 0, 0]))
    )
    link_a = plant.AddRigidBody("link_a", SpatialInertia.Zero())  # massless hinge links
    link_b = plant.AddRigidBody("link_b", SpatialInertia.Zero())
    cargo = plant.AddRigidBody(
        "cargo", SpatialInertia(c.mass, np.zeros(3), UnitInertia.PointMass(np.zeros(3)))
    )
    joints["a"] = plant.AddJoint(RevoluteJoint("a", tip, link_a.body_frame(), [0, 0, 1]))
    joints["b"] = plant.AddJoint(
        RevoluteJoint("b", link_a.body_frame(), link_b.body_frame(), [1, 0, 0])
    )
    joints["cable"] = plant.AddJoint(
        PrismaticJoint("cable", link_b.body_frame(), cargo.body_frame(), [0, -1, 0])
    )
    plant.Finalize()
    return plant, joints


def symbolic_cargo_motion(crane3d, q_all, v_all, a_all):
    """v_G and a_G by symbolic differentiation of the position-level kinematics only
    (kinematics3d's rotations, boom direction and cable direction), independent of the
    hand-written rates and accelerations of the plant."""
    names = ["surge", "sway", "heave", "roll", "pitch", "yaw", "sigma", "beta", "theta", "phi", "l"]
    q = [symbolic.Variable(n) for n in names]
    qd = [symbolic.Variable(n + "_d") for n in names]
    qdd = [symbolic.Variable(n + "_dd") for n in names]
    surge, sway, heave, roll, pitch, yaw, sigma, beta, theta, phi, l = map(symbolic.Expression, q)
    b = crane3d.crane.boom
    ship = f3.ship_frame(
        (roll, 0, 0), (pitch, 0, 0), (yaw, 0, 0), (surge, 0, 0), (sway, 0, 0), (heave, 0, 0)
    )
    pivot = f3.ship_point(ship, k3.pivot_offset(b.pivot_distance, b.pivot_angle))[0]
    e = k3.boom_frame(ship, (sigma, 0), (beta, 0)).e
    r = f3.add(
        pivot, f3.scale(b.length, e), f3.scale(l, k3.cable_direction(theta, phi, sigma - yaw))
    )
    r = np.array(r)
    v = symbolic.Jacobian(r, q) @ np.array(qd)
    a = symbolic.Jacobian(v, q + qd) @ np.array(qd + qdd)
    env = {}
    for vars_, vals in ((q, q_all), (qd, v_all), (qdd, a_all)):
        env.update(dict(zip(vars_, vals)))
    return (
        np.array([x.Evaluate(env) for x in v]),
        np.array([x.Evaluate(env) for x in a]),
        np.array([x.Evaluate(env) for x in r]),
    )


def random_case(rng, crane3d):
    motion = [
        tuple(rng.uniform(-1, 1, 3) * s)
        for s in (
            [0.5] * 3,
            [0.5] * 3,
            [1.0] * 3,
            [0.1, 0.2, 0.3],
            [0.05, 0.1, 0.2],
            [0.05, 0.1, 0.2],
        )
    ]
    q = (
        rng.uniform(-1.5, 1.5),
        rng.uniform(0.2, 1.2),
        rng.uniform(-0.6, 0.6),
        rng.uniform(-0.6, 0.6),
    )
    v = tuple(rng.uniform(-0.5, 0.5, 4))
    l0 = crane3d.crane.cargo.cable_length
    hoist = (l0 * rng.uniform(0.5, 1.0), rng.uniform(-1, 1), rng.uniform(-0.5, 0.5))
    static = holding_torques_3d(crane3d, q[0], q[1])[1]
    torques = (rng.uniform(-1, 1) * 0.3 * abs(static), rng.uniform(-1, 1) * 2 * abs(static))
    return motion, q, v, hoist, torques


def inverse_dynamics_error(crane: Crane3d, cases: int = 12, seed: int = 11) -> float:
    """The largest error, relative to the larger of the two torques, of the plant's forward
    dynamics against MultibodyPlant's inverse dynamics over ``cases`` random ship motions (six
    degrees of freedom), states, hoist motions and torques: MBP must give back the slew and
    luff torques and zero torque on the cargo's two hinges. The cargo's drag (eq 5.2) is applied
    to MBP as an external force through its own Jacobian and velocity."""
    plant, joints = multibody_crane3d(crane)
    context = plant.CreateDefaultContext()
    world = plant.world_frame()
    cargo_frame = plant.GetBodyByName("cargo").body_frame()
    rng = np.random.default_rng(seed)
    worst = 0.0
    for _ in range(cases):
        motion, q, v, hoist, (tau_s, tau_l) = random_case(rng, crane)
        qdd = crane3d_accelerations(q, v, motion, hoist, tau_s, tau_l, crane.numbers)
        surge, sway, heave, roll, pitch, yaw = motion
        q_all = [m[0] for m in motion] + list(q) + [hoist[0]]
        v_all = [m[1] for m in motion] + list(v) + [hoist[1]]
        a_all = [m[2] for m in motion] + list(qdd) + [hoist[2]]
        with np.errstate(invalid="ignore"):  # numpy's ufuncs on symbolic objects
            v_g, a_g, r_g = symbolic_cargo_motion(crane, q_all, v_all, a_all)
        ship = {
            "x": sway,
            "y": heave,
            "z": tuple(-s for s in surge),
            "yaw": tuple(-s for s in yaw),
            "pitch": pitch,
            "roll": roll,
        }
        qv, vv, vdot = (
            np.zeros(plant.num_positions()),
            np.zeros(plant.num_velocities()),
            np.zeros(plant.num_velocities()),
        )

        ship.update(slew=(q[0], v[0], qdd[0]), luff=(q[1], v[1], qdd[1]))
        for name, triple in ship.items():
            j = joints[name]
            qv[j.position_start()], vv[j.velocity_start()], vdot[j.velocity_start()] = triple
        # The cargo's hinge angles from the cable's direction in the tip frame.
        plant.SetPositions(context, qv)
        X_WT = plant.GetFrameByName("tip").CalcPoseInWorld(context)
        u_t = X_WT.rotation().inverse().multiply(r_g - X_WT.translation()) / hoist[0]
        qv[joints["a"].position_start()] = np.arctan2(u_t[0], -u_t[1])
        qv[joints["b"].position_start()] = -np.arcsin(u_t[2])
        qv[joints["cable"].position_start()] = hoist[0]
        plant.SetPositions(context, qv)
        cols = [joints[n].velocity_start() for n in ("a", "b", "cable")]
        J = plant.CalcJacobianTranslationalVelocity(
            context, JacobianWrtVariable.kV, cargo_frame, np.zeros(3), world, world
        )
        plant.SetVelocities(context, vv)
        vv[cols] = np.linalg.solve(J[:, cols], v_g - J @ vv)
        plant.SetVelocities(context, vv)
        bias = plant.CalcBiasTranslationalAcceleration(
            context, JacobianWrtVariable.kV, cargo_frame, np.zeros(3), world, world
        )[:, 0]
        vdot[cols] = np.linalg.solve(J[:, cols], a_g - bias - J @ vdot)
        forces = MultibodyForces(plant)
        plant.CalcForceElementsContribution(context, forces)
        u = (r_g - X_WT.translation()) / hoist[0]
        v_perp = v_g - (v_g @ u) * u
        cargo = crane.crane.cargo
        forces.mutable_generalized_forces()[:] += J.T @ (-2.0 * cargo.damping * cargo.mass * v_perp)
        tau = plant.CalcInverseDynamics(context, vdot, forces)
        scale = max(abs(tau_s), abs(tau_l), 1.0)
        worst = max(
            worst,
            abs(tau[joints["slew"].velocity_start()] - tau_s) / scale,
            abs(tau[joints["luff"].velocity_start()] - tau_l) / scale,
            abs(tau[cols[0]]) / scale,
            abs(tau[cols[1]]) / scale,
        )
    return worst
