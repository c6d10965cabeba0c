"""The landing in Drake's ``MultibodyPlant`` (issue 28): the reduced model's scene with the
container as a rigid body on its four compliant corners (``builders.landing_scene``), so that
the reduced model (``systems.LandingPlant``, the lanes) can be checked against it on the same
realisations (``compare_with_reduced``).

The scene is the reduced model's (``builders.landing``), written in the deck's frame: the
world's origin is the landing point's mean place, x outboard, z up (the crane plane's x, y),
y along the container's length. The reduced model's deck translates and does not turn, so in
its frame the only change is the frame's acceleration a_D, applied to the container as the
force -m a_D (exact for a translating frame); the deck is then fixed (``AddDeck`` on the world)
and Drake's contact (the corners one by one, Coulomb friction with Drake's stiction model) acts
on it. The rope and the winch (``RopeWinch``) are the reduced model's own functions
(``physics.landing.rope_force``, ``winch_acceleration``) from the boom tip's point, taken
relative to the deck, to the container's centre (the hook: ASSUMPTION, as in the reduced
model), applied as an externally applied spatial force. The routine is the same
``LandingRoutineController`` on the same measurements.
"""

from __future__ import annotations

import math

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.math import SpatialForce, SpatialVelocity
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph, ExternallyAppliedSpatialForce
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import BasicVector, DiagramBuilder, LeafSystem
from pydrake.systems.primitives import LogVectorOutput, Multiplexer

from cranedrake.builders.landing import (
    DECK_X,
    DECK_Y,
    LOG_PERIOD,
    SUMS,
    TIP_X,
    TIP_Y,
    AddLandingMotion,
    AddLandingRoutine,
    LandingRecord,
    LandingScene,
    _affine,
    _rows,
    landing_metrics,
    landing_start,
    point_motions,
    scene_offsets,
)
from cranedrake.builders.landing_scene import AddContainer, AddDeck
from cranedrake.params import require
from cranedrake.params.landing import Container, Hoist, LandingRoutine, landing_numbers
from cranedrake.physics.hoist import rope_dissipation
from cranedrake.physics.landing import bottom_gap, rope_force, winch_acceleration
from cranedrake.seas.ship_motion import MotionComponents
from cranedrake.units import THESIS_GRAVITY


class RopeWinch(LeafSystem):
    """The hoist rope and its winch on the container body (module docstring). Continuous
    state [L, L'] (the paid-out length and rate). Inputs: ``body_poses`` and
    ``body_velocities`` (the plant's), ``tip`` [x, z, x', z'] of the boom tip relative to
    the deck, ``deck_acceleration`` [x'', z''], ``winch_command`` [u]. Outputs:
    ``spatial_forces`` (for the plant's applied spatial force input), ``winch`` [L, L'],
    ``tension`` [T], ``gap`` [g, g'] (the container's bottom above the deck). Doubles only:
    not in a linearised loop."""

    def __init__(self, body, numbers):
        super().__init__()
        self._body, self._p = body.index(), numbers
        self.DeclareContinuousState(2)
        self.poses_input = self.DeclareAbstractInputPort(
            "body_poses", AbstractValue.Make([RigidTransform()])
        )
        self.velocities_input = self.DeclareAbstractInputPort(
            "body_velocities", AbstractValue.Make([SpatialVelocity()])
        )
        self.tip_input = self.DeclareVectorInputPort("tip", 4)
        self.deck_input = self.DeclareVectorInputPort("deck_acceleration", 2)
        self.winch_input = self.DeclareVectorInputPort("winch_command", 1)
        body = {self.poses_input.ticket(), self.velocities_input.ticket()}
        rope = body | {self.tip_input.ticket(), self.all_state_ticket()}
        self.forces_output = self.DeclareAbstractOutputPort(
            "spatial_forces", lambda: AbstractValue.Make([ExternallyAppliedSpatialForce()]),
            self._forces, prerequisites_of_calc=rope | {self.deck_input.ticket()},
        )  # fmt: skip
        self.winch_output = self.DeclareVectorOutputPort(
            "winch", 2, self._winch, prerequisites_of_calc={self.all_state_ticket()}
        )
        self.tension_output = self.DeclareVectorOutputPort(
            "tension", 1, self._tension, prerequisites_of_calc=rope
        )
        self.gap_output = self.DeclareVectorOutputPort(
            "gap", 2, self._gap, prerequisites_of_calc=body
        )

    def _centre(self, context):
        X = self.poses_input.Eval(context)[int(self._body)]
        V = self.velocities_input.Eval(context)[int(self._body)]
        p, v = X.translation(), V.translational()
        return p[0], p[2], v[0], v[2]

    def _rope(self, context):
        length, rate = context.get_continuous_state_vector().CopyToVector()
        p = self._p
        d = rope_dissipation(p.ea, p.mass, length, p.rope_damping_ratio, p.gravity)
        x, z, vx, vz = self._centre(context)
        return rope_force(x, z, vx, vz, *self.tip_input.Eval(context), length, rate, p.ea, d)

    def _forces(self, context, output):
        fx, fz, _ = self._rope(context)
        ax, az = self.deck_input.Eval(context)
        m = self._p.mass
        f = ExternallyAppliedSpatialForce()
        f.body_index = self._body
        f.p_BoBq_B = np.zeros(3)
        f.F_Bq_W = SpatialForce(np.zeros(3), np.array([fx - m * ax, 0.0, fz - m * az]))
        output.set_value([f])

    def DoCalcTimeDerivatives(self, context, derivatives):
        length, rate = context.get_continuous_state_vector().CopyToVector()
        p = self._p
        u = self.winch_input.Eval(context)[0]
        acc = winch_acceleration(rate, u, p.winch_speed, p.winch_acceleration, p.winch_gain)
        derivatives.get_mutable_vector().SetFromVector(np.array([rate, acc]))

    def _winch(self, context, output: BasicVector):
        output.SetFromVector(context.get_continuous_state_vector().CopyToVector())

    def _tension(self, context, output: BasicVector):
        output.SetAtIndex(0, self._rope(context)[2])

    def _gap(self, context, output: BasicVector):
        _, z, _, vz = self._centre(context)  # the deck's frame: the deck at 0
        output.SetFromVector([bottom_gap(z, self._p.height, 0.0), vz])


def simulate_multibody_landing(
    sea, crane, lighter, horizon: float, scene: LandingScene = LandingScene(),
    container: Container = Container(), hoist: Hoist = Hoist(),
    routine: LandingRoutine = LandingRoutine(), accuracy: float = 1e-6,
) -> LandingRecord:  # fmt: skip
    """One landing in the multibody scene (module docstring), for ``horizon`` seconds: a
    ``LandingRecord`` in the reduced model's terms (the crane's plane: the container's centre,
    the tip and the deck where the reduced model has them) with ``landing_metrics``'
    criteria, EN 13852-1's velocities included."""
    require(math.isfinite(horizon) and 0 < horizon <= 3600, "horizon", "in (0, 3600] s", horizon)
    g = THESIS_GRAVITY
    p = landing_numbers(container, hoist, g)
    c, omega = point_motions(sea, crane, lighter, scene)
    builder = DiagramBuilder()
    plant, _ = AddMultibodyPlantSceneGraph(builder, 0.0)
    plant.mutable_gravity_field().set_gravity_vector([0.0, 0.0, -g])
    body = AddContainer(plant, container)
    AddDeck(plant, RigidTransform(), (4.0 * container.length, 4.0 * container.length), container)
    plant.Finalize()
    motion = AddLandingMotion(builder, c, omega, scene)
    tip_x0, tip_y0, deck0 = scene_offsets(scene)
    # the deck's place [x_D, y_D, x_D', y_D'] and acceleration, and the tip relative to it
    deck_rows = [DECK_X, DECK_Y, DECK_X + 1, DECK_Y + 1]
    place = _affine(builder, _rows(SUMS, deck_rows), [tip_x0, deck0, 0.0, 0.0])
    deck_acc = _affine(builder, _rows(SUMS, [DECK_X + 2, DECK_Y + 2]), [0.0, 0.0])
    tip_rows = _rows(SUMS, [TIP_X, TIP_Y, TIP_X + 1, TIP_Y + 1]) - _rows(SUMS, deck_rows)
    tip = _affine(builder, tip_rows, [0.0, tip_y0 - deck0, 0.0, 0.0])
    for system in (place, deck_acc, tip):
        builder.Connect(motion.sums, system.get_input_port())
    rope = builder.AddSystem(RopeWinch(body, p))
    builder.Connect(plant.get_body_poses_output_port(), rope.poses_input)
    builder.Connect(plant.get_body_spatial_velocities_output_port(), rope.velocities_input)
    builder.Connect(tip.get_output_port(), rope.tip_input)
    builder.Connect(deck_acc.get_output_port(), rope.deck_input)
    builder.Connect(rope.forces_output, plant.get_applied_spatial_force_input_port())
    ctrl = AddLandingRoutine(
        builder, routine, hoist, p.mass * g, (c, omega, scene), rope.gap_output,
        motion.relative, rope.winch_output,
    )  # fmt: skip
    builder.Connect(ctrl.command_output, rope.winch_input)
    push = builder.AddSystem(ContactPush(plant))
    builder.Connect(plant.get_contact_results_output_port(), push.get_input_port())
    loads = builder.AddSystem(Multiplexer([1, 1]))
    builder.Connect(rope.tension_output, loads.get_input_port(0))
    builder.Connect(push.get_output_port(), loads.get_input_port(1))
    logs = {
        "state": LogVectorOutput(plant.get_state_output_port(), builder, LOG_PERIOD),
        "winch": LogVectorOutput(rope.winch_output, builder, LOG_PERIOD),
        "loads": LogVectorOutput(loads.get_output_port(), builder, LOG_PERIOD),
        "gap": LogVectorOutput(rope.gap_output, builder, LOG_PERIOD),
        "phase": LogVectorOutput(ctrl.phase_output, builder, LOG_PERIOD),
        "command": LogVectorOutput(ctrl.command_output, builder, LOG_PERIOD),
        "tip": LogVectorOutput(motion.tip, builder, LOG_PERIOD),
        "deck": LogVectorOutput(motion.deck, builder, LOG_PERIOD),
        "place": LogVectorOutput(place.get_output_port(), builder, LOG_PERIOD),
    }
    diagram = builder.Build()
    sim = Simulator(diagram)
    ctx = sim.get_mutable_context()
    # the reduced model's start, in the deck's frame: less the deck's place and velocity
    start = landing_start(c, omega, scene, container, p).state
    d = MotionComponents(c, omega).evaluate([0.0])[:, :2, 0]  # rows x (value, rate)
    x0, z0 = start[0] - (tip_x0 + d[2, 0]), start[1] - (deck0 + d[3, 0])
    pc = plant.GetMyMutableContextFromRoot(ctx)
    plant.SetFreeBodyPose(pc, body, RigidTransform(RotationMatrix.MakeZRotation(np.pi / 2),
                                                   [x0, 0.0, z0]))  # fmt: skip
    v = np.zeros(6)
    v[3], v[5] = start[2] - d[2, 1], start[3] - d[3, 1]
    plant.SetVelocities(pc, v)
    rope.GetMyMutableContextFromRoot(ctx).get_mutable_continuous_state_vector().SetFromVector(
        start[4:6]
    )
    sim.get_mutable_integrator().set_target_accuracy(accuracy)
    sim.get_mutable_integrator().set_maximum_step_size(0.01)
    sim.AdvanceTo(horizon)
    data = {k: log.FindLog(ctx) for k, log in logs.items()}
    q = data["state"].data()
    # the container's centre back in the crane's plane: its place in the deck's frame plus
    # the deck's
    rel = np.vstack([q[4], q[6], q[7 + 3], q[7 + 5]])
    state = np.vstack([rel + data["place"].data(), data["winch"].data()])
    rec = LandingRecord(
        t=data["state"].sample_times(), state=state, loads=data["loads"].data(),
        gap=data["gap"].data(), phase=data["phase"].data()[0],
        command=data["command"].data()[0], tip=data["tip"].data(), deck=data["deck"].data(),
    )  # fmt: skip
    rec.metrics = landing_metrics(rec, container, hoist)
    return rec


class ContactPush(LeafSystem):
    """The deck's push on the container: the sum of the vertical contact forces of the
    plant's point contacts [N]."""

    def __init__(self, plant):
        super().__init__()
        from pydrake.multibody.plant import ContactResults

        self.DeclareAbstractInputPort("contact_results", AbstractValue.Make(ContactResults()))
        self.DeclareVectorOutputPort("push", 1, self._push)

    def _push(self, context, output: BasicVector):
        results = self.get_input_port().Eval(context)
        total = 0.0
        for i in range(results.num_point_pair_contacts()):
            total += abs(results.point_pair_contact_info(i).contact_force()[2])
        output.SetAtIndex(0, total)


def compare_with_reduced(setup, seeds=(1, 2), start_height: float = 4.0, after_s: float = 1.0):
    """The reduced model (the landing lanes) against the multibody scene on the same
    realisations: for each seed of ``setup``'s sea (``files.scenario_landing.LandingSetup``),
    a naive landing from ``start_height`` [m], run to ``after_s`` past the reduced model's
    touchdown; per seed the impact speeds [m/s] and the rope's peak tensions over the weight,
    and their relative differences."""
    from dataclasses import replace

    from cranedrake.lanes.landing import LandingLane, run_landing_lanes

    routine = replace(setup.routine, mode="naive", lift_off=False)
    scene = replace(setup.scene, start_height=start_height)
    out = []
    for seed in seeds:
        sea = replace(setup.sea, seed=seed)
        lane = LandingLane(sea, setup.crane_table, setup.lighter_table, scene, setup.container,
                           setup.hoist, routine)  # fmt: skip
        horizon = 4.0 * (start_height + 2.0) / routine.descent_speed  # long enough to land
        (first,) = run_landing_lanes([lane], round(horizon, 1))
        end = round(first["touchdown_time_s"] + after_s, 1)
        (reduced,) = run_landing_lanes([lane], end)
        mbp = simulate_multibody_landing(
            sea, setup.crane_table, setup.lighter_table, end, scene, setup.container,
            setup.hoist, routine,
        ).metrics  # fmt: skip
        row = {"seed": seed}
        for key in ("impact_speed_m_s", "snap_load_factor"):
            a, b = reduced[key], mbp[key]
            row[key] = (a, b)
            row[f"{key}_rel_diff"] = abs(a - b) / abs(b)
        out.append(row)
    return out
