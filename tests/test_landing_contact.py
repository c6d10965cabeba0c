"""The landing's contact in Drake's MultibodyPlant (``builders.landing_scene``) against the
analytic impact and the law integrated alone: a container dropped flat on a still deck (its
peak force and rebound by energy, its restitution by Hunt and Crossley's phase-plane
integral), one resting on a tilted deck, held below the friction angle and sliding above it at
g (sin a - mu cos a), and one on a rolling deck that starts to slide at the friction angle."""

import math
from dataclasses import replace

import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.multibody.math import SpatialVelocity
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput
from scipy.integrate import solve_ivp

from cranedrake.builders.landing_scene import (
    AddContainer,
    AddDeck,
    corner_contact,
    corner_points,
    deck_scene,
    drop_container,
)
from cranedrake.params import ParameterError
from cranedrake.params.landing import Container
from cranedrake.physics import hoist

CONTAINER = Container()


def _scene(container, deck_tilt=0.0, gravity=True, stiction=1e-3):
    return deck_scene(container, deck_tilt, gravity, stiction)


def _rest_height(c):
    """The container's centre above the deck with its corners just touching it."""
    return c.height / 2


_drop = drop_container


def test_a_flat_drop_s_peak_force_and_rebound_are_the_energy_balance_s():
    """Undamped corners, dropped 0.1 m: the four corners in parallel (4 k / 2) stop it with
    F_max = m g (1 + sqrt(1 + v^2 K / (m g^2))), v = sqrt(2 g h); it rebounds to the height it
    fell from (no energy lost)."""
    c = replace(CONTAINER, corner_dissipation=0.0)
    t, z, vz, az, g = _drop(c, 0.1, horizon=0.6)
    k, _ = corner_contact(c)
    force = c.mass * (np.max(az) + g)
    want = hoist.impact_peak_force(c.mass, math.sqrt(2 * g * 0.1), 4 * k, g)
    assert force == pytest.approx(want, rel=5e-3)
    after = np.argmax(z < 0) + np.argmax(z[np.argmax(z < 0) :] >= 0)  # leaves the deck
    assert np.max(z[after:]) == pytest.approx(0.1, rel=5e-3)


def test_a_touchdown_s_restitution_is_hunt_and_crossley_s():
    """Without gravity, at 1 m/s onto the deck: the exit speed is e v, e from the law's
    phase-plane integral (a function of d v alone), for the container's own dissipation."""
    c = CONTAINER
    t, z, vz, _, _ = _drop(c, 0.01, speed=1.0, gravity=False, horizon=0.1)
    assert z[-1] > 0 and vz[-1] > 0  # back off the deck
    _, d = corner_contact(c)
    assert vz[-1] == pytest.approx(hoist.restitution(1.0, d), rel=1e-3)
    assert 0.4 < vz[-1] < 0.6  # the ASSUMPTION's 0.5 at 1 m/s


def test_the_drop_is_the_law_integrated_alone():
    """The same drop as four corners' one_sided_force on a point mass: the reduced model the
    landing's lanes use, against the MultibodyPlant (heights within 10 micrometres)."""
    c = CONTAINER
    t, z, _, _, g = _drop(c, 0.1, horizon=0.8)
    k, d = corner_contact(c)

    def rhs(_, y):
        return [y[1], -g + 4 * hoist.one_sided_force(-y[0], -y[1], k, d) / c.mass]

    sol = solve_ivp(rhs, (0, t[-1]), [0.1, 0.0], rtol=1e-11, atol=1e-13, dense_output=True)
    assert np.max(np.abs(sol.sol(t)[0] - z)) < 1e-5


@pytest.mark.parametrize("tilt_deg, slides", [(14.0, False), (20.0, True)])
def test_on_a_tilted_deck_it_holds_below_the_friction_angle_and_slides_above(tilt_deg, slides):
    """mu = 0.3 (16.7 deg): at 14 deg the container stays (Drake's stiction creeps below its
    tolerance); at 20 deg it slides down the slope at g (sin a - mu cos a)."""
    c = CONTAINER
    a = math.radians(tilt_deg)
    plant, body, sim, state, _ = _scene(c, deck_tilt=a)
    ctx = sim.get_mutable_context()
    pc = plant.GetMyMutableContextFromRoot(ctx)
    k, _ = corner_contact(c)
    sink = c.mass * 9.81 * math.cos(a) / (4 * k)  # resting on its corners
    n = np.array([0.0, -math.sin(a), math.cos(a)])  # the deck's normal
    X = RigidTransform(RollPitchYaw(a, 0, 0), n * (c.height / 2 - sink))
    plant.SetFreeBodyPose(pc, body, X)
    sim.AdvanceTo(1.0)
    s = state.FindLog(ctx)
    down = np.array([0.0, -math.cos(a), -math.sin(a)])  # down the slope
    travel = (s.data()[4:7].T - X.translation()) @ down
    g = -plant.gravity_field().gravity_vector()[2]
    if not slides:
        assert abs(travel[-1]) < 2e-3
        return
    t = s.sample_times()
    late = t > 0.2  # after the corners settle
    accel = np.polyfit(t[late], travel[late], 2)[0] * 2
    assert accel == pytest.approx(g * (math.sin(a) - c.friction * math.cos(a)), rel=0.02)


def test_a_bad_container_or_deck_is_refused_by_name():
    for key, value in (("mass", 0.0), ("length", -1.0), ("friction", math.nan),
                       ("corner_stiffness", 0.0), ("corner_dissipation", -1.0)):  # fmt: skip
        with pytest.raises(ParameterError, match=key):
            replace(CONTAINER, **{key: value})
    builder = DiagramBuilder()
    plant, _ = AddMultibodyPlantSceneGraph(builder, 0.0)
    with pytest.raises(ParameterError, match="deck size"):
        AddDeck(plant, RigidTransform(), (0.0, 5.0), CONTAINER)
    assert corner_points(CONTAINER).shape == (4, 3)


def test_on_a_rolling_deck_it_starts_to_slide_at_the_friction_angle():
    """A massive deck rolling slowly (0.02 rad/s about an axis under the container, from
    10 deg): the container rides with it until the roll reaches the friction angle,
    a* = atan(mu) = 16.7 deg, and then slides down the slope at g (sin a - mu cos a), which
    grows as g sqrt(1 + mu^2) w t past it. So it has slid d = 2 cm (past Drake's stiction
    creep) when t = (6 d / (g sqrt(1 + mu^2) w))^(1/3) after a*: at 17.66 deg, by hand."""
    from pydrake.multibody.tree import RevoluteJoint, SpatialInertia, UnitInertia

    c = CONTAINER
    builder = DiagramBuilder()
    plant, _ = AddMultibodyPlantSceneGraph(builder, 0.0)
    deck = plant.AddRigidBody("deck", SpatialInertia(1e9, np.zeros(3), UnitInertia(1e3, 1e3, 1e3)))
    roll = plant.AddJoint(
        RevoluteJoint("roll", plant.world_frame(), deck.body_frame(), np.array([1.0, 0.0, 0.0]))
    )
    AddDeck(plant, RigidTransform(), (30.0, 30.0), c, body=deck)
    body = AddContainer(plant, c)
    plant.set_stiction_tolerance(1e-3)
    plant.Finalize()
    state = LogVectorOutput(plant.get_state_output_port(), builder, 1e-2)
    sim = Simulator(builder.Build())
    sim.get_mutable_integrator().set_target_accuracy(1e-8)
    ctx = sim.get_mutable_context()
    pc = plant.GetMyMutableContextFromRoot(ctx)
    a0, rate = math.radians(10.0), 0.02
    roll.set_angle(pc, a0)
    roll.set_angular_rate(pc, rate)
    k, _ = corner_contact(c)
    sink = c.mass * 9.81 * math.cos(a0) / (4 * k)
    n = np.array([0.0, -math.sin(a0), math.cos(a0)])
    plant.SetFreeBodyPose(
        pc, body, RigidTransform(RollPitchYaw(a0, 0, 0), n * (c.height / 2 - sink))
    )
    plant.SetFreeBodySpatialVelocity(
        pc, body, SpatialVelocity([rate, 0, 0], np.cross([rate, 0, 0], n * c.height / 2))
    )
    sim.AdvanceTo(8.0)
    log = state.FindLog(ctx)
    q = log.data()
    angle = q[0]  # the deck's roll (its joint is the first position)
    # the container's distance from the axis along the deck, down the slope
    down = np.array([np.zeros_like(angle), -np.cos(angle), -np.sin(angle)])
    travel = np.sum((q[plant.num_positions() - 3 : plant.num_positions()]) * down, axis=0)
    slipping = np.flatnonzero(travel > 0.02)  # 2 cm down the deck
    assert slipping.size, "it never slid"
    mu, g = c.friction, 9.81
    late = (6 * 0.02 / (g * math.sqrt(1 + mu * mu) * rate)) ** (1 / 3)
    want = math.atan(mu) + rate * late
    assert math.degrees(angle[slipping[0]]) == pytest.approx(math.degrees(want), abs=0.25)
