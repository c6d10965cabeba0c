"""The landing's multibody scene (issue 28): the container as a rigid body with compliant
corners, and the lighter's deck, in Drake's ``MultibodyPlant`` and ``SceneGraph``, so that
touchdown, bouncing, sliding, re-hit and lift-off come from Drake's contact model.

* ``AddContainer(plant, container)``: the box's mass and inertia (uniform density), its
  visual box, and one small collision sphere at each bottom corner, its bottom on the box's
  bottom face (Drake's advice for a box on a face: a single point of deepest penetration
  would jump from corner to corner). Each corner carries the container's contact material:
  point stiffness, Hunt and Crossley dissipation and Coulomb friction.
* ``AddDeck(plant, X_WD, ...)``: a deck of given size whose top face is the frame D's x-y
  plane (z up), welded to ``body`` (the world, or a lighter's body), with the same material.
* ``deck_scene`` and ``drop_container``: the container over a fixed (optionally tilted) deck,
  and a drop onto it, logged at 0.1 ms: the contact's checks (``tests/test_landing_contact``)
  and ``reproduce``'s ``landing.drop_test_rel_err``.

Drake combines two materials in contact as springs in series, k = k_1 k_2 / (k_1 + k_2), and
weights their dissipations by the other's stiffness, d = (k_2 d_1 + k_1 d_2) / (k_1 + k_2); with
the deck's material the container's (ASSUMPTION: a steel deck as stiff as the castings), a
corner meets the deck with k / 2 and d (``params.landing.corner_contact``), which the drop
test checks against ``physics.hoist.one_sided_force`` integrated alone. In a continuous
plant (time step 0) the normal force is exactly Hunt and Crossley's, f = k x (1 + d x').
"""

from __future__ import annotations

import numpy as np
from pydrake.geometry import (
    AddContactMaterial,
    Box,
    ProximityProperties,
    Sphere,
)
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph, CoulombFriction
from pydrake.multibody.tree import SpatialInertia
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput

from cranedrake.params import require
from cranedrake.params.landing import Container, corner_contact  # noqa: F401 (re-exported)

#: ASSUMPTION: the corner spheres' radius [m]: small against the box (a corner casting's
#: rounding); the contact law does not depend on it.
CORNER_RADIUS = 0.05
#: The deck's thickness in the scene [m] (its top face is what the cargo meets).
DECK_THICKNESS = 0.5


def contact_material(container: Container) -> ProximityProperties:
    """The container's (and the deck's) contact material as Drake proximity properties."""
    props = ProximityProperties()
    mu = container.friction
    AddContactMaterial(
        dissipation=container.corner_dissipation,
        point_stiffness=container.corner_stiffness,
        friction=CoulombFriction(mu, mu),
        properties=props,
    )
    return props


def corner_points(container: Container) -> np.ndarray:
    """(4, 3): the corner spheres' centres in the container's frame (its centre; x along its
    length, y across, z up)."""
    r = CORNER_RADIUS
    x, y, z = container.length / 2 - r, container.width / 2 - r, -container.height / 2 + r
    return np.array([[sx * x, sy * y, z] for sx in (-1, 1) for sy in (-1, 1)])


def AddContainer(plant, container: Container, name: str = "container"):
    """The container as a free rigid body with its visual box and its four corner contacts
    (module docstring); returns the body."""
    c = container
    inertia = SpatialInertia.SolidBoxWithMass(c.mass, c.length, c.width, c.height)
    body = plant.AddRigidBody(name, inertia)
    if plant.geometry_source_is_registered():
        plant.RegisterVisualGeometry(
            body, RigidTransform(), Box(c.length, c.width, c.height), f"{name}_visual",
            np.array([0.8, 0.45, 0.1, 1.0]),
        )  # fmt: skip
        props = contact_material(c)
        for i, p in enumerate(corner_points(c)):
            plant.RegisterCollisionGeometry(
                body, RigidTransform(p), Sphere(CORNER_RADIUS), f"{name}_corner{i}", props
            )
    return body


def AddDeck(plant, X_WD: RigidTransform, size, container: Container, body=None, name="deck"):
    """A deck ``size`` = (length, width) [m] whose top face is frame D's x-y plane (z up),
    fixed to ``body`` (default: the world) at ``X_WD``, with the container's material (module
    docstring)."""
    length, width = (float(v) for v in size)
    require(
        np.isfinite(length) and np.isfinite(width) and length > 0 and width > 0,
        "deck size",
        "(length, width) > 0 m",
        size,
    )
    body = plant.world_body() if body is None else body
    X_DG = RigidTransform([0.0, 0.0, -DECK_THICKNESS / 2])
    shape = Box(length, width, DECK_THICKNESS)
    X = X_WD.multiply(X_DG)
    plant.RegisterCollisionGeometry(body, X, shape, name, contact_material(container))
    plant.RegisterVisualGeometry(body, X, shape, f"{name}_visual", np.array([0.5, 0.5, 0.55, 1]))
    return body


#: The drop's log period [s]: a contact lasts about 30 ms.
DROP_LOG_PERIOD = 1e-4


def deck_scene(container: Container, deck_tilt: float = 0.0, gravity: bool = True,
               stiction: float = 1e-3):  # fmt: skip
    """The container free over a 30 m square deck at the world's origin, rolled by
    ``deck_tilt`` [rad], in a continuous plant simulated at accuracy 1e-9: (plant, body,
    simulator, state log, acceleration log)."""
    builder = DiagramBuilder()
    plant, _ = AddMultibodyPlantSceneGraph(builder, 0.0)
    if not gravity:
        plant.mutable_gravity_field().set_gravity_vector([0.0, 0.0, 0.0])
    body = AddContainer(plant, container)
    AddDeck(
        plant, RigidTransform(RollPitchYaw(deck_tilt, 0, 0), [0, 0, 0]), (30.0, 30.0), container
    )
    plant.set_stiction_tolerance(stiction)
    plant.Finalize()
    state = LogVectorOutput(plant.get_state_output_port(), builder, DROP_LOG_PERIOD)
    accel = LogVectorOutput(
        plant.get_generalized_acceleration_output_port(), builder, DROP_LOG_PERIOD
    )
    sim = Simulator(builder.Build())
    sim.get_mutable_integrator().set_target_accuracy(1e-9)
    return plant, body, sim, state, accel


def drop_container(container: Container, height: float, speed: float = 0.0,
                   gravity: bool = True, horizon: float = 1.0):  # fmt: skip
    """The container dropped flat from ``height`` [m] (its bottom above the deck) at
    ``speed`` [m/s] downward onto the still deck (``deck_scene``): (t, the bottom's height,
    its vertical velocity, its vertical acceleration, g) over ``horizon`` [s]."""
    require(np.isfinite(height) and height >= 0, "height", ">= 0 m", height)
    plant, body, sim, state, accel = deck_scene(container, gravity=gravity)
    ctx = sim.get_mutable_context()
    pc = plant.GetMyMutableContextFromRoot(ctx)
    rest = container.height / 2  # its centre with the corners just touching
    plant.SetFreeBodyPose(pc, body, RigidTransform([0, 0, rest + height]))
    v = np.zeros(6)
    v[5] = -speed
    plant.SetVelocities(pc, v)
    sim.AdvanceTo(horizon)
    g = -plant.gravity_field().gravity_vector()[2]
    s, a = state.FindLog(ctx), accel.FindLog(ctx)
    return s.sample_times(), s.data()[6] - rest, s.data()[12], a.data()[5], g
