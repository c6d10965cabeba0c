"""The planar crane on a ship (Figs 5.x cross-checks, 6.3, 6.5, 6.7):

    ship ──roll, heave, sway──► boom tip kinematics / boom-cargo plant ──cable──► DiscreteTimeDelay(tau)
                                    ▲                                                  │
                                    │                                           delayed_cable
                       boom angle (FIXED, IDEAL) / torque (PID)                        ▼
                                    └────────── boom PID ◄── DelayedFeedbackLaw (eqs 5.4, 5.14)

Three boom drives:

* ``BoomDrive.FIXED``: the boom is rigid on the deck at its nominal luff angle (the
  uncontrolled crane of Figs 6.3-6.5). Plant: ``CargoPendulum`` (eq 5.3) under a
  ``BoomTipKinematics`` fed a constant boom angle.
* ``BoomDrive.IDEAL``: the boom follows the law's reference exactly, including its
  acceleration (the boom tip follows the law, as in the linear analysis of section 5.3).
* ``BoomDrive.PID``: the coupled ``BoomCargoPlant`` driven by the luff torque of a PID that
  tracks the reference (section 5.5, Fig 5.5b; the thesis's ch 6 simulations). Without a law,
  the PID holds the nominal angle.
* ``BoomDrive.COMPUTED_TORQUE``: the same plant driven by the torque computed from its own
  dynamics (eq 5.15, Fig 5.5a; ``systems.ComputedTorqueDrive``) on ideal sensors.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np
from pydrake.systems.analysis import SimulatorConfig
from pydrake.systems.framework import Context, Diagram, DiagramBuilder

from cranedrake.builders.parts import (
    BOOM_MOTION,
    BOOM_STATE,
    CABLE,
    TIP,
    TORQUE,
    AddBoomCargoPlant,
    AddBoomPid,
    AddBoomReference,
    AddBoomTipKinematics,
    AddCableDelay,
    AddComputedTorqueDrive,
    AddLoggers,
    AddMotionReferenceUnit,
    AddShipMotion,
    fill_delay_line,
    motion_channel,
    simulate_crane,
    simulator_config,
    start_boom_on_reference,
    start_mru,
)
from cranedrake.builders.strike import PlanarStrikeGeometry, StrikeMonitor
from cranedrake.files.record import RunRecord
from cranedrake.params import Crane, DelayedFeedback
from cranedrake.params.mru import Mru
from cranedrake.physics.kinematics import UnreachableTipTarget
from cranedrake.systems import CargoPendulum
from cranedrake.systems.compiled import CompiledCargoPendulum


class BoomDrive(enum.Enum):
    FIXED = "fixed"
    IDEAL = "ideal"
    PID = "pid"
    COMPUTED_TORQUE = "computed_torque"


@dataclass
class CraneDiagram:
    """Handles to a built crane diagram (``build_crane_diagram``)."""

    diagram: Diagram
    crane: Crane
    motion: object  # params.ShipMotion, seas.MotionComponents or seas.MeasuredMotion
    feedback: DelayedFeedback | None
    drive: BoomDrive
    ship: object  # ShipMotionPorts (builders.AddShipMotion)
    plant: object  # CargoPendulum or BoomCargoPlant
    law: object | None
    delay: object | None
    pid: object | None
    mru: object | None  # systems.MotionReferenceUnit, or None (exact motion)
    boom_reference: object  # output port: [beta, beta', beta''] the boom is told to follow
    boom_angle: object  # output port whose first element is the boom's angle beta
    tip_port: object  # output port: the tip's [x, y, x', y', x'', y'']
    finest_period: float  # the shortest of the delay's sample period and the log period
    loggers: dict  # {key: (VectorLogSink, Channel)}

    def default_config(self) -> SimulatorConfig:
        """Error-controlled RK3 at 1e-7, steps at most T/20 (the delay line's samples bound
        the step in a controlled run)."""
        return simulator_config("runge_kutta3", self.crane.cargo.period / 20, 1e-7)

    def initial_context(self, theta0: float = 0.0, theta_dot0: float = 0.0) -> Context:
        """A context with the cable at (theta0, theta_dot0) and the boom at its reference.

        The delay line is filled with the constant history theta(t) = theta0, theta' =
        theta'' = 0 for t < 0 (``fill_delay_line``), and the boom starts where the law (or,
        without a law, the nominal angle beta_0) puts it. With the PID drive the boom also
        starts at its reference rate, and the PID's integrator at the torque that holds the
        boom still, so the run starts without a jump in the reference.
        """
        context = self.diagram.CreateDefaultContext()
        start_mru(context, self.mru, self.motion)
        if self.feedback is not None and self.delay is None:  # open loop: fix the input
            self.diagram.get_input_port().FixValue(context, [theta0, 0.0, 0.0])
        if self.delay is not None:
            fill_delay_line(context, self.delay, theta0)
        if self.drive is BoomDrive.PID:
            start_boom_on_reference(
                context,
                self.plant,
                self.boom_reference,
                self.pid,
                self.crane,
                self.crane.pid.ki,
                theta0,
                theta_dot0,
            )
        elif self.drive is BoomDrive.COMPUTED_TORQUE:  # no integrator to preload
            start_boom_on_reference(
                context, self.plant, self.boom_reference, None, self.crane, 0.0, theta0, theta_dot0
            )
        else:
            self.plant.set_cable_state(
                self.plant.GetMyMutableContextFromRoot(context), theta0, theta_dot0
            )
        return context

    def strike_monitor(self, clearance: float = 0.0) -> StrikeMonitor:
        """The monitor that ends a run when the cargo strikes the boom (``StrikeMonitor``)."""
        geometry = PlanarStrikeGeometry(
            self.crane,
            self.ship,
            self.plant,
            self.boom_angle,
            self.tip_port,
            self.plant.cargo_position_output,
        )
        return StrikeMonitor(self.crane, geometry, self.plant, clearance)

    def simulate(
        self,
        horizon: float,
        theta0: float = 0.0,
        theta_dot0: float = 0.0,
        config: SimulatorConfig | None = None,
        progress=None,
        clearance: float = 0.0,
    ) -> RunRecord:
        """Simulate from ``initial_context(theta0, theta_dot0)`` for ``horizon`` seconds under
        Drake's ``config`` (default: ``default_config()``); ``progress(t, horizon)``, if
        given, is called as the run advances.

        The run stops if the cargo strikes the boom (crosses its line, or comes within
        ``clearance`` [m] of it; a start already there is refused): the record's
        ``strike_time`` says when. ``events["min_boom_clearance_m"]`` is the smallest distance
        from the cargo's centre to the boom's centre line over the run's samples."""
        config = self.default_config() if config is None else config
        try:
            return simulate_crane(
                self.diagram,
                self.initial_context(theta0, theta_dot0),
                horizon,
                config,
                self.loggers,
                self.strike_monitor(clearance),
                self.finest_period,
                progress,
            )
        except ValueError as error:  # the compiled law's acos or sqrt out of its domain
            if self.law is None or "out of domain" not in str(error):
                raise
            raise UnreachableTipTarget(
                "the law's tip target x_p = x_0 + k l sin(theta(t - tau)) went beyond the "
                "boom's reach during the run: eq 5.13 needs |u| = |x_p - d cos(phi + alpha)| "
                f"/ L < 1 (Drake: {error}). Reduce the gain k or the hoist length l, or move "
                "x_0."
            ) from error


def build_crane_diagram(
    crane: Crane,
    motion,
    feedback: DelayedFeedback | None = None,
    drive: BoomDrive = BoomDrive.PID,
    log_period: float | None = None,
    x0: float | None = None,
    close_loop: bool = True,
    compiled: bool = True,
    mru: Mru | None = None,
) -> CraneDiagram:
    """Wire ship motion, boom, cargo and (optionally) the delayed-feedback controller.

    ``motion``: anything ``AddShipMotion`` takes (the thesis's sinusoids, a realised sea, a
    measured record).

    ``feedback=None`` is the uncontrolled crane; then ``drive`` may be FIXED (rigid boom) or
    PID (boom held at beta_0 by its servo). With a law, ``drive`` is IDEAL or PID. ``x0`` is
    the tip's inertial reference (default: the nominal tip position). ``log_period`` defaults
    to the delay's sample period, or T/200 uncontrolled.

    ``close_loop=False`` (with a law) leaves the delay line out: the diagram is then purely
    continuous, with the law's input exported as ``delayed_cable`` and the plant's cable
    signal as ``cable``, ready for ``Linearize`` (``cranedrake.stability.linearization``).

    ``compiled`` (the default): the plant, the boom tip and the law evaluated in C++
    (``systems.compiled``: the same functions, compiled once into Drake's
    ``SymbolicVectorSystem``s); ``compiled=False`` builds them as the Python LeafSystems, the
    reference. The computed-torque drive is a Python LeafSystem in both.

    ``mru``: the law reads the ship's roll and sway as this motion reference unit measures
    them (``systems.MotionReferenceUnit``; started on its stationary response to a sum of
    sinusoids); None: exactly. Without a law there is nothing to read it: it is left out.
    """
    drive = BoomDrive(drive)
    if not close_loop and feedback is None:
        raise ValueError("close_loop=False needs a feedback law: it opens the loop at the delay")
    if feedback is not None and drive is BoomDrive.FIXED:
        raise ValueError(
            "drive must be BoomDrive.IDEAL or BoomDrive.PID when a feedback law is "
            "given; BoomDrive.FIXED is the uncontrolled crane"
        )
    if log_period is None:
        log_period = feedback.sample_period if feedback is not None else crane.cargo.period / 200.0

    builder = DiagramBuilder()
    ship = AddShipMotion(builder, motion)
    # the MRU serves the law: an uncontrolled crane reads nothing (as the 3-D builder's)
    unit, measured = AddMotionReferenceUnit(
        builder, mru if feedback is not None else None, ship, ("roll", "heave", "sway")
    )
    law, reference = AddBoomReference(
        builder, crane, feedback, measured["roll"], x0, compiled, measured["sway"]
    )
    pid = None
    channels = {"cable": None, "boom": None}  # the record's column order
    if drive is BoomDrive.PID:
        plant = AddBoomCargoPlant(builder, crane, ship, compiled=compiled)
        pid = AddBoomPid(builder, crane.pid, reference, plant.boom_state_output)
        builder.Connect(pid.get_output_port_control(), plant.torque_input)
        tip_port = plant.tip_output
        channels["boom"] = (plant.boom_state_output, BOOM_STATE)
        channels["torque"] = (pid.get_output_port_control(), TORQUE)
    elif drive is BoomDrive.COMPUTED_TORQUE:
        plant = AddBoomCargoPlant(builder, crane, ship, compiled=compiled)
        torque = AddComputedTorqueDrive(builder, crane, reference, plant, ship)
        tip_port = plant.tip_output
        channels["boom"] = (plant.boom_state_output, BOOM_STATE)
        channels["torque"] = (torque, TORQUE)
    else:
        tip = AddBoomTipKinematics(builder, crane.boom, ship, reference, compiled)
        pendulum = CompiledCargoPendulum if compiled else CargoPendulum
        plant = builder.AddNamedSystem("cargo_pendulum", pendulum(crane.cargo))
        builder.Connect(tip.tip_output, plant.tip_input)
        tip_port = tip.tip_output
        channels["boom"] = (reference, BOOM_MOTION)

    delay = None
    if law is not None and close_loop:
        delay = AddCableDelay(builder, feedback, plant.cable_output, law)
    elif law is not None:
        builder.ExportInput(law.delayed_cable_input, "delayed_cable")
        builder.ExportOutput(plant.cable_output, "cable")

    channels["cable"] = (plant.cable_output, CABLE)
    channels.update(
        roll=(ship.roll_output, motion_channel("roll", "rad")),
        heave=(ship.heave_output, motion_channel("heave", "m")),
        sway=(ship.sway_output, motion_channel("sway", "m")),
        tip=(tip_port, TIP),
    )
    if unit is not None:
        for name, unit_name in (("roll", "rad"), ("sway", "m")):
            channels[f"measured_{name}"] = (
                measured[name],
                motion_channel(f"measured_{name}", unit_name),
            )
    loggers = AddLoggers(builder, channels, log_period)
    diagram = builder.Build()
    diagram.set_name("crane")
    return CraneDiagram(
        diagram=diagram,
        crane=crane,
        motion=motion,
        feedback=feedback,
        drive=drive,
        ship=ship,
        plant=plant,
        law=law,
        delay=delay,
        pid=pid,
        mru=unit,
        boom_reference=reference,
        boom_angle=channels["boom"][0],
        tip_port=tip_port,
        loggers=loggers,
        finest_period=min(log_period, feedback.sample_period if feedback else np.inf),
    )
