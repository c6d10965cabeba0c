"""The slewing crane on a ship moving in six degrees of freedom:

    ship ──6 DOF──► Crane3dPlant (slew, luff, spherical cargo, hoist l(t)) ──cable, cable_out_of_plane──►
      │               ▲ slew torque  ▲ luff torque                              DiscreteTimeDelay(tau), (tau_s)
      │        Saturation      Saturation                                                │
      │          slew PID        luff PID  ◄── rate limiters ◄── SwingFeedbackLaw3d ◄────┘
      └───────────────────────────────────────────────────────────────────► (eqs 5.4, 5.12-5.14 in 3-D)
    operator: TrajectorySources of S-curves for the slew heading, the luff angle and the hoist

While the hoist moves, the delay lines are ``ScheduledDelayLine``s, tau(t) = tau sqrt(l(t) / l_0),
unless ``SwingFeedback.scale_delay_with_period`` is False. Without a law the drives follow the
operator's commands (the uncontrolled crane: the boom is held
on the deck at the commanded slew and luff by its servos). The limits (``params.ActuatorLimits``)
are Drake primitives: a rate limiter (r' = sat(x' + K (x - r), +-w_max), an ``Integrator`` and a
``Saturation``) between each reference and its PID, and a ``Saturation`` on each PID's torque.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from pydrake.systems.analysis import SimulatorConfig
from pydrake.systems.framework import Context, Diagram, DiagramBuilder
from pydrake.systems.primitives import (
    ConstantVectorSource,
    Demultiplexer,
    DiscreteTimeDelay,
    Multiplexer,
)

from cranedrake.builders.crane3d_parts import (
    AddDrive,
    Crane3dStrikeGeometry,
    min_boom_clearance_3d,
    saturation_times,
)
from cranedrake.builders.operator import (
    PEAK_ACCELERATION,
    PEAK_RATE,
    AddOperatorProfile,
    Move,
    check_moves,
)
from cranedrake.builders.parts import (
    BOOM_STATE,
    CABLE,
    AddLoggers,
    AddMotionReferenceUnit,
    AddShipMotion,
    fill_delay_line,
    motion_channel,
    run_simulation,
    simulator_config,
    start_mru,
)
from cranedrake.builders.strike import StrikeMonitor
from cranedrake.files.record import Channel, RunRecord
from cranedrake.params import Cargo
from cranedrake.params._checks import require
from cranedrake.params.crane3d import Crane3d, SwingFeedback
from cranedrake.params.mru import Mru
from cranedrake.seas.wind import AddWind, WindComponents
from cranedrake.systems.crane3d_plant import (
    SHIP_PORTS,
    SHIP_UNITS,
    Crane3dPlant,
    holding_torques_3d,
)
from cranedrake.systems.scheduled_delay import ScheduledDelayLine, scheduled_steps
from cranedrake.systems.swing_feedback3d import SwingFeedbackLaw3d

CABLE_IN = CABLE  # the planar crane's cable channel (builders.parts)
CABLE_OUT = Channel(("phi", "phi_dot", "phi_ddot"), ("rad", "rad/s", "rad/s^2"))
SLEW = Channel(("sigma", "sigma_dot"), ("rad", "rad/s"))
LUFF = BOOM_STATE
REFERENCES = Channel(
    ("sigma_ref", "sigma_ref_dot", "sigma_ref_ddot", "beta_ref", "beta_ref_dot", "beta_ref_ddot"),
    ("rad", "rad/s", "rad/s^2") * 2,
)
TIP3 = Channel(("tip_x", "tip_y", "tip_z", "tip_vx", "tip_vy", "tip_vz"), ("m",) * 3 + ("m/s",) * 3)
CARGO3 = Channel(("cargo_x", "cargo_y", "cargo_z"), ("m",) * 3)
HOIST = Channel(("l", "l_dot", "l_ddot"), ("m", "m/s", "m/s^2"))
DEMANDS = {
    axis: Channel((f"{axis}_rate_demand", f"{axis}_torque_demand"), ("rad/s", "N m"))
    for axis in ("slew", "luff")
}
#: What each drive's PID is told to follow (after its rate limiter): [r, r'].
COMMANDS = {
    axis: Channel((f"{axis}_command", f"{axis}_command_rate"), ("rad", "rad/s"))
    for axis in ("slew", "luff")
}


#: A winch's limits (ASSUMPTION: offshore crane winches hoist at up to about 2 m/s, at an
#: acceleration well under 1 m/s^2; twice the rate and the acceleration are allowed).
MAX_HOIST_RATE = 4.0
MAX_HOIST_ACCELERATION = 2.0


@dataclass(frozen=True)
class OperatorCommands:
    """The operator's moves, each a tuple of ``operator.Move`` on its axis: ``slew`` to a
    heading [rad, from outboard, positive toward the bow], ``luff`` to a radius [m, the tip's
    horizontal distance from the slew axis on a level ship], ``hoist`` to a cable length [m]."""

    slew: tuple = ()
    luff: tuple = ()
    hoist: tuple = ()

    def __post_init__(self):
        for name in ("slew", "luff", "hoist"):
            moves = tuple(getattr(self, name))
            object.__setattr__(self, name, moves)
            for m in moves:
                require(isinstance(m, Move), f"operator {name} move", "an operator.Move", m, name)
            check_moves(moves, name)
        for m in self.slew:
            require(
                -math.pi < m.target <= math.pi,
                "operator slew target",
                "in (-pi, pi] rad",
                m.target,
                "slew",
            )
        for m in self.hoist:
            require(
                Cargo.MIN_CABLE_LENGTH <= m.target <= Cargo.MAX_CABLE_LENGTH,
                "operator hoist target",
                f"a cable length in [{Cargo.MIN_CABLE_LENGTH:g}, {Cargo.MAX_CABLE_LENGTH:g}] m",
                m.target,
                "hoist",
            )

    def check_hoist(self, cable_length: float) -> None:
        """Each hoist move within a winch's rate and acceleration (``MAX_HOIST_RATE``,
        ``MAX_HOIST_ACCELERATION``; the S-curve's peaks, ``operator.PEAK_RATE`` and
        ``PEAK_ACCELERATION``), from ``cable_length`` (the cable's start) on."""
        length = cable_length
        for i, m in enumerate(self.hoist):
            span = abs(m.target - length)
            rate, accel = PEAK_RATE * span / m.duration, PEAK_ACCELERATION * span / m.duration**2
            require(
                rate <= MAX_HOIST_RATE and accel <= MAX_HOIST_ACCELERATION,
                f"operator hoist move {i} ({length:g} m to {m.target:g} m in {m.duration:g} s)",
                f"within a winch's {MAX_HOIST_RATE:g} m/s and {MAX_HOIST_ACCELERATION:g} m/s^2 "
                f"(it peaks at {rate:.3g} m/s, {accel:.3g} m/s^2: give it a longer duration)",
                m.duration,
                "hoist",
            )
            length = m.target

    def luff_moves(self, boom_length: float) -> tuple:
        """The luff moves as luff angles, beta = acos(radius / L) (level ship)."""
        out = []
        for m in self.luff:
            require(
                0 < m.target < boom_length,
                "operator luff target (radius)",
                f"in (0, {boom_length:.6g}) m (the boom's length)",
                m.target,
                "luff",
            )
            out.append(Move(m.start, m.duration, math.acos(m.target / boom_length)))
        return tuple(out)

    @property
    def end(self) -> float:
        """When the last move ends [s] (0 without moves)."""
        return max(
            [m.end for axis in (self.slew, self.luff, self.hoist) for m in axis], default=0.0
        )


@dataclass
class Crane3dDiagram:
    """Handles to a built 3-D crane diagram (``build_crane3d_diagram``)."""

    diagram: Diagram
    crane: Crane3d
    motion: object
    feedback: SwingFeedback | None
    operator: OperatorCommands
    ship: object  # ShipMotionPorts
    plant: object
    law: object | None
    delays: dict  # {"luff": ..., "slew": ...}: DiscreteTimeDelay, or ScheduledDelayLine when
    #               the hoist moves and the delays follow the period
    drives: dict  # {"slew": DrivePorts, "luff": DrivePorts}
    references: object  # output port [sigma, sigma', sigma'', beta, beta', beta'']
    hoist: object  # output port [l, l', l'']
    finest_period: float
    loggers: dict
    mru: object | None = None  # systems.MotionReferenceUnit the laws read (None: exact)

    def default_config(self) -> SimulatorConfig:
        """Error-controlled RK3 at 1e-7, steps at most T/20 (as the planar crane's)."""
        return simulator_config("runge_kutta3", self.crane.cargo.period / 20, 1e-7)

    def initial_context(self, theta0: float = 0.0, phi0: float = 0.0) -> Context:
        """The cable at (theta0, phi0) at rest, the delay lines filled with that constant
        history (as ``parts.fill_delay_line``), the boom on its references at their rates, the
        rate limiters at the references, and the PIDs' integrators at the torques that hold
        the boom still (``holding_torques_3d``)."""
        context = self.diagram.CreateDefaultContext()
        start_mru(context, self.mru, self.motion)
        if self.diagram.HasInputPort("delayed_swing"):  # the loop opened for linearization
            self.diagram.GetInputPort("delayed_swing").FixValue(
                context, [theta0, 0.0, 0.0, phi0, 0.0, 0.0]
            )
        for plane, delay in self.delays.items():
            start = theta0 if plane == "luff" else phi0
            fill_delay_line(context, delay, start)
        plant_context = self.plant.GetMyMutableContextFromRoot(context)
        # The references depend on the cable's delayed history only, not the plant's state.
        refs = self.references.Eval(self.references.get_system().GetMyContextFromRoot(context))
        self.plant.set_state(
            plant_context, (refs[0], refs[3], theta0, phi0), (refs[1], refs[4], 0.0, 0.0)
        )
        l0 = self.hoist.Eval(self.hoist.get_system().GetMyContextFromRoot(context))[0]
        holding = holding_torques_3d(self.crane, refs[0], refs[3], l0)
        parts = None
        if self.law is not None and self.law.feedback_references_output is not None:
            port = self.law.feedback_references_output
            parts = port.Eval(self.law.GetMyContextFromRoot(context))
        for axis, index, torque in (("slew", 0, holding[0]), ("luff", 3, holding[1])):
            drive = self.drives[axis]
            if drive.limiter is not None:
                drive.limiter.GetMyMutableContextFromRoot(context).SetContinuousState([refs[index]])
            if drive.priority is not None:
                drive.priority.set_references(
                    drive.priority.GetMyMutableContextFromRoot(context), parts[index], refs[index]
                )
            ki = (self.crane.slew.pid if axis == "slew" else self.crane.crane.pid).ki
            if ki > 0:
                drive.pid.GetMyMutableContextFromRoot(context).SetContinuousState(
                    [float(torque) / ki]
                )
        return context

    def strike_monitor(self, clearance: float = 0.0) -> StrikeMonitor:
        """The monitor that ends a run when the cargo strikes the boom (``StrikeMonitor``)."""
        geometry = Crane3dStrikeGeometry(self.crane, self.plant, self.ship_ports, self.hoist)
        return StrikeMonitor(self.crane, geometry, self.plant, clearance)

    @property
    def ship_ports(self):
        return [getattr(self.ship, f"{n}_output") for n in SHIP_PORTS]

    def simulate(
        self,
        horizon: float,
        theta0: float = 0.0,
        phi0: float = 0.0,
        config: SimulatorConfig | None = None,
        progress=None,
        clearance: float = 0.0,
    ) -> RunRecord:
        """Simulate from ``initial_context(theta0, phi0)``; stops at a strike. The record's
        events give the smallest cargo-to-boom distance and, per drive, the time [s] its rate
        and its torque were at their limits (``saturation_times``)."""
        config = self.default_config() if config is None else config
        context = self.initial_context(theta0, phi0)
        monitor = self.strike_monitor(clearance)
        monitor.check_start(context)
        simulator = run_simulation(
            self.diagram,
            context,
            horizon,
            config,
            progress,
            monitor,
            finest_period=self.finest_period,
        )
        run = RunRecord.from_loggers(
            self.loggers,
            simulator.get_context(),
            horizon,
            steps=simulator.get_integrator().get_num_steps_taken(),
            strike_time=monitor.strike_time,
        )
        run.events.update(saturation_times(run, self.crane))
        run.events["min_boom_clearance_m"] = min_boom_clearance_3d(run, self.crane)
        return run


def AddSwingDelay(builder: DiagramBuilder, plane: str, feedback, signal_port, delayed_port,
                  hoist_port=None, l0: float | None = None, longest: float | None = None):  # fmt: skip
    """The delay line of one plane's law (``feedback``, a ``DelayedFeedback``) from
    ``signal_port`` [x, x', x''] to ``delayed_port``: Drake's ``DiscreteTimeDelay`` of tau, or
    with ``hoist_port`` [l, l', l''] a ``ScheduledDelayLine`` (tau sqrt(l / ``l0``)) long
    enough for cables up to ``longest`` [m]. Returns the delay line."""
    if hoist_port is None:
        delay = builder.AddNamedSystem(
            f"{plane}_delay", DiscreteTimeDelay(feedback.sample_period, feedback.delay_steps, 3)
        )
        builder.Connect(signal_port, delay.get_input_port())
        builder.Connect(delay.get_output_port(), delayed_port)
        return delay
    most = scheduled_steps(max(longest, l0), l0, feedback.delay_steps, 10**9)
    delay = builder.AddNamedSystem(
        f"{plane}_delay",
        ScheduledDelayLine(feedback.sample_period, feedback.delay_steps, l0, most, 3),
    )
    builder.Connect(signal_port, delay.signal_input)
    builder.Connect(hoist_port, delay.hoist_input)
    builder.Connect(delay.delayed_output, delayed_port)
    return delay


def build_crane3d_diagram(
    crane: Crane3d,
    motion,
    feedback: SwingFeedback | None = None,
    operator: OperatorCommands | None = None,
    log_period: float | None = None,
    close_loop: bool = True,
    rate_limiter_gain: float | None = None,
    mru: Mru | None = None,
    wind: WindComponents | None = None,
) -> Crane3dDiagram:
    """Wire ship motion, operator, the 3-D crane and (optionally) the two delayed-feedback
    laws (module docstring).

    ``motion``: anything ``AddShipMotion`` takes. ``feedback=None`` is the uncontrolled crane.
    ``log_period`` defaults to the laws' sample period, or T/200 uncontrolled.
    ``close_loop=False`` (with a law) leaves the delay lines out and exports the law's delayed
    inputs as one port ``delayed_swing`` [theta, theta', theta'', phi_c, phi_c', phi_c''] and
    the plant's cable signals as ``swing`` (the same), for ``Linearize``. ``rate_limiter_gain``
    K [1/s] (default
    5 w0) pulls a rate-limited reference back onto its target after the limit. ``mru``: the
    laws read the ship's six motions as this motion reference unit measures them
    (``systems.MotionReferenceUnit``); None: exactly. ``wind``: the air's velocity at the
    cargo (``seas.wind.wind_components``; None: still air), acting through the crane's
    ``drag`` (``params.wind.CargoDrag``).
    """
    if not isinstance(crane, Crane3d):
        raise TypeError(f"crane must be a params.Crane3d; got {type(crane).__name__}")
    operator = OperatorCommands() if operator is None else operator
    if not close_loop and feedback is None:
        raise ValueError("close_loop=False needs a feedback law: it opens the loop at the delays")
    cargo, boom = crane.crane.cargo, crane.crane.boom
    if log_period is None:
        log_period = feedback.sample_period if feedback is not None else cargo.period / 200.0
    gain = 5.0 * cargo.natural_frequency if rate_limiter_gain is None else rate_limiter_gain

    builder = DiagramBuilder()
    ship = AddShipMotion(builder, motion)
    slew_cmd = AddOperatorProfile(builder, "operator_slew", crane.slew_angle, operator.slew)
    luff_cmd = AddOperatorProfile(
        builder, "operator_luff", boom.luff_angle, operator.luff_moves(boom.length)
    )
    operator.check_hoist(cargo.cable_length)
    hoist = AddOperatorProfile(builder, "hoist", cargo.cable_length, operator.hoist)
    plant = builder.AddNamedSystem("crane3d_plant", Crane3dPlant(crane))
    for name in SHIP_PORTS:
        builder.Connect(getattr(ship, f"{name}_output"), plant.GetInputPort(name))
    builder.Connect(hoist, plant.hoist_input)
    if wind is not None:
        builder.Connect(AddWind(builder, wind), plant.wind_input)

    law, delays, unit = None, {}, None
    if feedback is None:
        refs = builder.AddNamedSystem("operator_references", Multiplexer([3, 3]))
        builder.Connect(slew_cmd, refs.get_input_port(0))
        builder.Connect(luff_cmd, refs.get_input_port(1))
        references = refs.get_output_port()
    else:
        law = builder.AddNamedSystem("swing_feedback_law", SwingFeedbackLaw3d(crane, feedback))
        unit, measured = AddMotionReferenceUnit(builder, mru, ship, SHIP_PORTS)
        for name in SHIP_PORTS:
            builder.Connect(measured[name], law.GetInputPort(name))
        builder.Connect(hoist, law.hoist_input)
        builder.Connect(slew_cmd, law.slew_command_input)
        builder.Connect(luff_cmd, law.luff_command_input)
        planes = (
            ("luff", plant.cable_output, law.delayed_cable_input),
            ("slew", plant.cable_out_of_plane_output, law.delayed_out_of_plane_input),
        )
        if not close_loop:  # one input and one output, [in-plane (3), out-of-plane (3)]
            opened = builder.AddNamedSystem("delayed_swing", Demultiplexer([3, 3]))
            swing = builder.AddNamedSystem("swing", Multiplexer([3, 3]))
            builder.ExportInput(opened.get_input_port(), "delayed_swing")
            builder.ExportOutput(swing.get_output_port(), "swing")
        for i, (plane, signal, delayed) in enumerate(planes):
            fb = getattr(feedback, plane)
            if not close_loop:
                builder.Connect(opened.get_output_port(i), delayed)
                builder.Connect(signal, swing.get_input_port(i))
            elif fb is None:
                zero = builder.AddNamedSystem(f"{plane}_unused", ConstantVectorSource(np.zeros(3)))
                builder.Connect(zero.get_output_port(), delayed)
            else:
                scheduled = feedback.scale_delay_with_period and operator.hoist
                longest = max([cargo.cable_length] + [m.target for m in operator.hoist])
                delays[plane] = AddSwingDelay(builder, plane, fb, signal, delayed,
                                              hoist if scheduled else None,
                                              cargo.cable_length, longest)  # fmt: skip
        references = law.references_output
    split = builder.AddNamedSystem("references", Demultiplexer([3, 3]))
    builder.Connect(references, split.get_input_port())
    aware = [None, None]  # the laws' feedback parts (saturation-aware: systems.rate_limiter)
    if law is not None and law.feedback_references_output is not None:
        parts = builder.AddNamedSystem("feedback_references", Demultiplexer([3, 3]))
        builder.Connect(law.feedback_references_output, parts.get_input_port())
        aware = [parts.get_output_port(0), parts.get_output_port(1)]
    lim = crane.limits
    drives = {
        "slew": AddDrive(
            builder,
            "slew",
            crane.slew.pid,
            lim.slew_rate,
            lim.slew_torque,
            gain,
            split.get_output_port(0),
            plant.slew_state_output,
            plant.slew_torque_input,
            aware[0],
        ),
        "luff": AddDrive(
            builder,
            "luff",
            crane.crane.pid,
            lim.luff_rate,
            lim.luff_torque,
            gain,
            split.get_output_port(1),
            plant.boom_state_output,
            plant.luff_torque_input,
            aware[1],
        ),
    }

    channels = {
        "cable": (plant.cable_output, CABLE_IN),
        "cable_out_of_plane": (plant.cable_out_of_plane_output, CABLE_OUT),
        "slew": (plant.slew_state_output, SLEW),
        "luff": (plant.boom_state_output, LUFF),
        "references": (references, REFERENCES),
        "hoist": (hoist, HOIST),
        "tip": (plant.tip_output, TIP3),
        "cargo": (plant.cargo_position_output, CARGO3),
    }
    for axis, drive in drives.items():
        channels[f"{axis}_demands"] = (drive.demand, DEMANDS[axis])
        channels[f"{axis}_command"] = (drive.desired, COMMANDS[axis])
    for name in SHIP_PORTS:
        channels[name] = (getattr(ship, f"{name}_output"), motion_channel(name, SHIP_UNITS[name]))
    loggers = AddLoggers(builder, channels, log_period)
    diagram = builder.Build()
    diagram.set_name("crane3d")
    finest = min([log_period] + [getattr(feedback, p).sample_period for p in delays])
    return Crane3dDiagram(
        diagram=diagram,
        crane=crane,
        motion=motion,
        feedback=feedback,
        operator=operator,
        ship=ship,
        plant=plant,
        law=law,
        delays=delays,
        drives=drives,
        references=references,
        hoist=hoist,
        finest_period=finest,
        loggers=loggers,
        mru=unit,
    )
