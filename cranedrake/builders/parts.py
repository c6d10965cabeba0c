"""The parts every crane diagram is made of, as public ``AddXxx(builder, ...)`` helpers (in the
style of RussTedrake/manipulation's ``station.py``): each adds one element or sub-loop to a
``DiagramBuilder``, names it, and returns the system (or port) a caller wires next. The
builders in this package are made of them; a user can wire their own diagram from the same
parts:

    builder = DiagramBuilder()
    ship = AddShipMotion(builder, motion)
    plant = AddBoomCargoPlant(builder, crane, ship)
    law, reference = AddBoomReference(builder, crane, feedback, ship.roll_output)
    AddCableDelay(builder, feedback, plant.cable_output, law)
    pid = AddBoomPid(builder, crane.pid, reference, plant.boom_state_output)
    builder.Connect(pid.get_output_port_control(), plant.torque_input)
    loggers = AddLoggers(builder, {"cable": (plant.cable_output, CABLE)}, 0.01)

Also here: what starting and running such a diagram needs (the delay line's history, the boom
on its reference, Drake's ``SimulatorConfig``, progress, the cargo-strike monitor).
"""

from __future__ import annotations

import os

import numpy as np
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator, SimulatorConfig
from pydrake.systems.framework import DiagramBuilder, EventStatus
from pydrake.systems.primitives import ConstantVectorSource, LogVectorOutput, MatrixGain

from cranedrake.builders.strike import StrikeMonitor, min_boom_clearance
from cranedrake.files.interrupt import INTERRUPTED, simulating
from cranedrake.files.record import Channel, RunRecord
from cranedrake.params import Boom, Crane, DelayedFeedback, PidGains, ShipMotion
from cranedrake.physics.kinematics import (
    Motion,
    TipView,
)
from cranedrake.seas.measured import AddMeasuredMotion, MeasuredMotion
from cranedrake.seas.ship_motion import (
    AddShipMotionComponents,
    MotionComponents,
    ShipMotionPorts,
    from_harmonics,
)
from cranedrake.systems import (
    BoomCargoPlant,
    BoomTipKinematics,
    ComputedTorqueDrive,
    DelayedFeedbackLaw,
    MotionReferenceUnit,
    holding_torque,
    make_boom_pid,
    make_cable_delay,
)
from cranedrake.systems.compiled import (
    CompiledBoomCargoPlant,
    CompiledBoomTipKinematics,
    CompiledDelayedFeedbackLaw,
)


def motion_channel(name: str, unit: str) -> Channel:
    """[value, rate, acceleration] of one motion, e.g. roll [rad, rad/s, rad/s^2]."""
    return Channel(
        (name, f"{name}_rate", f"{name}_acceleration"), (unit, f"{unit}/s", f"{unit}/s^2")
    )


#: The channels of the crane's signals (names and units of each port's elements).
CABLE = Channel(("theta", "theta_dot", "theta_ddot"), ("rad", "rad/s", "rad/s^2"))
BOOM_STATE = Channel(("beta", "beta_dot"), ("rad", "rad/s"))
BOOM_MOTION = Channel(("beta", "beta_dot", "beta_ddot"), ("rad", "rad/s", "rad/s^2"))
TIP = Channel(
    tuple(f"tip_{f}" for f in TipView.get_fields()), ("m", "m", "m/s", "m/s", "m/s^2", "m/s^2")
)
TORQUE = Channel(("torque",), ("N m",))


def AddShipMotion(builder: DiagramBuilder, motion, name: str = "ship_motion") -> ShipMotionPorts:
    """The ship's prescribed motion, in Drake primitives: the thesis's sinusoids (a
    ``params.ShipMotion``, as its special case of a sum of sinusoids), a realised sea at the
    crane (``seas.MotionComponents``), or a measured record (``seas.MeasuredMotion``). Returns
    the ports ``roll_output``, ``pitch_output``, ``heave_output``, ``sway_output``,
    ``surge_output`` and ``yaw_output``, each [value, rate, acceleration] in the crane's
    convention."""
    if isinstance(motion, ShipMotion):
        motion = from_harmonics(motion)
    if isinstance(motion, MotionComponents):
        return AddShipMotionComponents(builder, motion, name)
    if isinstance(motion, MeasuredMotion):
        return AddMeasuredMotion(builder, motion, name)
    raise TypeError(
        f"motion must be a ShipMotion, MotionComponents or MeasuredMotion; got "
        f"{type(motion).__name__}"
    )


def AddBoomCargoPlant(
    builder: DiagramBuilder,
    crane: Crane,
    ship,
    reflected_inertia: float = 0.0,
    compiled: bool = True,
) -> BoomCargoPlant:
    """The coupled boom-cargo plant, its ``roll``, ``heave`` and ``sway`` inputs connected to
    ``ship`` (anything with ``roll_output``, ``heave_output`` and ``sway_output``: the ship
    source or the platform's deck). Its ``boom_torque`` input is left to the caller.
    ``reflected_inertia``: a drive's inertia at the boom (``BoomCargoPlant``). ``compiled``
    (the default): the same plant evaluated in C++ (``systems.compiled.CompiledBoomCargoPlant``);
    False: the Python LeafSystem."""
    kind = CompiledBoomCargoPlant if compiled else BoomCargoPlant
    plant = builder.AddNamedSystem("boom_cargo_plant", kind(crane, reflected_inertia))
    builder.Connect(ship.roll_output, plant.roll_input)
    builder.Connect(ship.heave_output, plant.heave_input)
    builder.Connect(ship.sway_output, plant.sway_input)
    return plant


def AddBoomTipKinematics(
    builder: DiagramBuilder, boom: Boom, ship, boom_port, compiled: bool = True
) -> BoomTipKinematics:
    """The tip of a boom that moves exactly as ``boom_port`` [beta, beta', beta''] says (fixed
    or ideally servoed), on the ship ``ship`` (as ``AddBoomCargoPlant``'s); ``compiled`` as
    there."""
    kind = CompiledBoomTipKinematics if compiled else BoomTipKinematics
    tip = builder.AddNamedSystem("boom_tip", kind(boom))
    builder.Connect(ship.roll_output, tip.roll_input)
    builder.Connect(ship.heave_output, tip.heave_input)
    builder.Connect(ship.sway_output, tip.sway_input)
    builder.Connect(boom_port, tip.boom_input)
    return tip


def AddBoomReference(
    builder: DiagramBuilder,
    crane: Crane,
    feedback: DelayedFeedback | None,
    roll_port,
    x0: float | None = None,
    compiled: bool = True,
    sway_port=None,
):
    """The boom's reference [beta, beta', beta'']: the delayed-feedback law (eqs 5.4, 5.14) fed
    by ``roll_port`` (and ``sway_port`` where the law cancels the translation:
    ``DelayedFeedback.cancel_translation``), the ship's motion as measured, or, without a law,
    the constant nominal angle beta_0.

    Returns ``(law, reference_port)``; ``law`` is None without feedback. The law's
    ``delayed_cable`` input is left to the caller (``AddCableDelay``, or exported to open the
    loop for linearization). ``compiled``: the law evaluated in C++
    (``systems.compiled.CompiledDelayedFeedbackLaw``)."""
    if feedback is None:
        hold = builder.AddNamedSystem(
            "boom_reference", ConstantVectorSource(np.array([crane.boom.luff_angle, 0.0, 0.0]))
        )
        return None, hold.get_output_port()
    kind = CompiledDelayedFeedbackLaw if compiled else DelayedFeedbackLaw
    law = builder.AddNamedSystem("delayed_feedback_law", kind(crane, feedback, x0))
    motions = {"roll": roll_port, "sway": sway_port}
    for name, port in motions.items():
        if law.HasInputPort(name):
            if port is None:
                raise ValueError(f"the law cancels the measured {name}: give its port")
            builder.Connect(port, law.GetInputPort(name))
    return law, law.boom_reference_output


def AddMotionReferenceUnit(builder: DiagramBuilder, mru, ship, channels):
    """The ship's motion reference unit (``systems.MotionReferenceUnit``) on the ``channels``
    of the ship's ports ``ship`` (``AddShipMotion``'s). Returns ``(unit, {channel: port})``,
    each port the measured [y, y', y'']; with ``mru=None``, ``(None, the true ports)``."""
    if mru is None:
        return None, {c: getattr(ship, f"{c}_output") for c in channels}
    unit = builder.AddNamedSystem("mru", MotionReferenceUnit(mru, channels))
    for c in channels:
        builder.Connect(getattr(ship, f"{c}_output"), unit.GetInputPort(c))
    return unit, {c: unit.GetOutputPort(f"{c}_measured") for c in channels}


def start_mru(context, unit, motion) -> None:
    """Start the MRU ``unit`` (or nothing, None) on its stationary response to ``motion`` if
    that is a sum of sinusoids (a realised sea, the thesis's harmonics); a measured record
    starts the filters at rest."""
    if unit is not None and isinstance(motion, (MotionComponents, ShipMotion)):
        unit.set_stationary(unit.GetMyMutableContextFromRoot(context), motion)


def AddCableDelay(builder: DiagramBuilder, feedback: DelayedFeedback, cable_port, law):
    """Drake's ``DiscreteTimeDelay`` of tau = ``feedback.delay`` from ``cable_port``
    [theta, theta', theta''] (true or measured) to the law's ``delayed_cable`` input."""
    delay = builder.AddNamedSystem("cable_delay", make_cable_delay(feedback))
    builder.Connect(cable_port, delay.get_input_port())
    builder.Connect(delay.get_output_port(), law.delayed_cable_input)
    return delay


def AddComputedTorqueDrive(
    builder: DiagramBuilder,
    crane: Crane,
    reference_port,
    plant,
    ship,
    pole_over_omega0: float | None = None,
):
    """The computed-torque luff drive (eq 5.15, ``systems.ComputedTorqueDrive``) on
    ``reference_port`` [beta, beta', beta''], reading the ``plant``'s boom and cable states
    and the ``ship``'s roll, heave and sway, its torque into the plant; returns the torque
    port."""
    kwargs = {} if pole_over_omega0 is None else {"pole_over_omega0": pole_over_omega0}
    drive = builder.AddNamedSystem("computed_torque_drive", ComputedTorqueDrive(crane, **kwargs))
    builder.Connect(reference_port, drive.reference_input)
    builder.Connect(plant.boom_state_output, drive.boom_state_input)
    builder.Connect(plant.cable_state_output, drive.cable_state_input)
    builder.Connect(ship.roll_output, drive.roll_input)
    builder.Connect(ship.heave_output, drive.heave_input)
    builder.Connect(ship.sway_output, drive.sway_input)
    builder.Connect(drive.torque_output, plant.torque_input)
    return drive.torque_output


def AddBoomPid(builder: DiagramBuilder, gains: PidGains, reference_port, estimated_state_port):
    """Drake's ``PidController`` on [beta, beta'] of ``reference_port`` (a [beta, beta',
    beta''] signal) against ``estimated_state_port`` [beta, beta']. Its ``control`` output (a
    torque, or a command in whatever unit the gains are in) is left to the caller."""
    pid = builder.AddNamedSystem("boom_pid", make_boom_pid(gains))
    select = builder.AddNamedSystem("reference_angle_and_rate", MatrixGain(np.eye(2, 3)))
    builder.Connect(reference_port, select.get_input_port())
    builder.Connect(select.get_output_port(), pid.get_input_port_desired_state())
    builder.Connect(estimated_state_port, pid.get_input_port_estimated_state())
    return pid


def AddLoggers(builder: DiagramBuilder, channels: dict, period: float) -> dict:
    """A ``LogVectorOutput`` every ``period`` seconds for each ``{key: (port, Channel)}``;
    returns ``{key: (logger, Channel)}`` for ``RunRecord.from_loggers``."""
    if not (np.isfinite(period) and period > 0):
        raise ValueError(f"log_period must be a finite time > 0 s; got {period!r}")
    loggers = {}
    for key, (port, channel) in channels.items():
        logger = LogVectorOutput(port, builder, period)
        logger.set_name(f"{key}_log")
        loggers[key] = (logger, channel)
    return loggers


# ---------------------------------------------------------------------------------------
# Starting and running a diagram
# ---------------------------------------------------------------------------------------


def fill_delay_line(context, delay, theta0: float) -> None:
    """The constant history theta = theta0, theta' = theta'' = 0 in every sample of a delay
    line of [theta, theta', theta''] (Drake's ``DiscreteTimeDelay``, N + 1 samples, or a
    ``systems.ScheduledDelayLine``, its capacity's: either one discrete state of samples x 3)
    in the root ``context`` (ASSUMPTION: a released cargo was held at theta0 long enough for
    the controller to settle to it)."""
    mine = delay.GetMyMutableContextFromRoot(context)
    samples = mine.get_discrete_state(0).size() // 3
    mine.SetDiscreteState(0, np.tile([theta0, 0.0, 0.0], samples))


def start_boom_on_reference(
    context,
    plant,
    reference_port,
    pid,
    crane: Crane,
    ki: float,
    theta0: float,
    theta_dot0: float = 0.0,
    torque_per_unit: float = 1.0,
) -> float:
    """Put the coupled plant's boom at its reference angle and rate, the cable at (theta0,
    theta_dot0), and the PID's integrator at the command that holds the boom still
    (``holding_torque`` / ``torque_per_unit``, e.g. N m per volt of a servo). Returns beta."""
    ref = Motion(reference_port.Eval(reference_port.get_system().GetMyContextFromRoot(context)))
    plant.set_state(
        plant.GetMyMutableContextFromRoot(context), ref.value, theta0, ref.rate, theta_dot0
    )
    if ki > 0:
        command = holding_torque(ref.value, theta0, crane) / torque_per_unit
        pid.GetMyMutableContextFromRoot(context).SetContinuousState([command / ki])
    return ref.value


def simulator_config(
    scheme: str = "runge_kutta3", max_step: float = 0.1, accuracy: float | None = 1e-7
) -> SimulatorConfig:
    """Drake's ``SimulatorConfig``: an error-controlled ``scheme`` at ``accuracy``, steps at
    most ``max_step``; ``accuracy=None`` is fixed steps of ``max_step``."""
    if accuracy is None:
        return SimulatorConfig(
            integration_scheme=scheme, max_step_size=max_step, use_error_control=False
        )
    return SimulatorConfig(
        integration_scheme=scheme, max_step_size=max_step, accuracy=accuracy, use_error_control=True
    )


def simulate_crane(
    diagram,
    context,
    horizon: float,
    config: SimulatorConfig,
    loggers: dict,
    monitor: StrikeMonitor,
    finest_period: float,
    progress=None,
) -> RunRecord:
    """Run a crane diagram from ``context`` (refusing a start on or above the boom's line),
    stopping at a strike; its ``RunRecord`` carries the strike time and, in ``events``, the
    smallest cargo-to-boom distance (``min_boom_clearance_m``)."""
    monitor.check_start(context)
    simulator = run_simulation(
        diagram, context, horizon, config, progress, monitor, finest_period=finest_period
    )
    run = RunRecord.from_loggers(
        loggers,
        simulator.get_context(),
        horizon,
        steps=simulator.get_integrator().get_num_steps_taken(),
        strike_time=monitor.strike_time,
    )
    run.events["min_boom_clearance_m"] = min_boom_clearance(run, monitor.crane)
    return run


#: The most integrator steps a run may take before it is refused (about five minutes of the
#: Python systems' work); the environment variable CRANEDRAKE_MAX_STEPS raises it.
DEFAULT_MAX_STEPS = 5_000_000


def max_steps() -> int:
    """The step limit: ``CRANEDRAKE_MAX_STEPS`` if set, else ``DEFAULT_MAX_STEPS``."""
    text = os.environ.get("CRANEDRAKE_MAX_STEPS", "")
    try:
        return int(float(text)) if text.strip() else DEFAULT_MAX_STEPS
    except ValueError:
        raise ValueError(f"CRANEDRAKE_MAX_STEPS must be a number of steps; got {text!r}") from None


def check_work(horizon: float, step: float) -> None:
    """Refuse, before it starts, a run that would take more than ``max_steps()`` steps of at
    most ``step`` seconds (the integrator's largest step, or the finest sampling)."""
    steps = horizon / step
    if steps > max_steps():
        raise ValueError(
            f"the run would take about {steps:.3g} integrator steps ({horizon:g} s at steps of "
            f"at most {step:.3g} s), over the limit of {max_steps():.3g}: shorten the horizon, "
            "coarsen the sampling, or set CRANEDRAKE_MAX_STEPS to raise the limit"
        )


def _watching(monitor):
    """The simulator's monitor: ``monitor`` (if any), after a check for ``INTERRUPTED``."""

    def watch(context):
        if INTERRUPTED.is_set():
            return EventStatus.ReachedTermination(None, "interrupted")
        return EventStatus.Succeeded() if monitor is None else monitor(context)

    return watch


def run_simulation(
    diagram,
    context,
    horizon: float,
    config: SimulatorConfig,
    progress=None,
    monitor=None,
    chunks: int = 50,
    finest_period: float = np.inf,
) -> Simulator:
    """Simulate ``diagram`` from ``context`` to ``horizon`` under ``config``
    (``ApplySimulatorConfig``), with an optional ``monitor`` (which may end the run), calling
    ``progress(t, horizon)`` ``chunks`` times along the way when given. ``finest_period``: the
    shortest period of the diagram's sampled parts and loggers, which bounds the steps; with
    the config's largest step it gives the work checked by ``check_work`` before the run.
    Returns the simulator."""
    if not (np.isfinite(horizon) and horizon > 0):
        raise ValueError(f"horizon must be a finite time > 0 s; got {horizon!r}")
    check_work(horizon, min(config.max_step_size, finest_period))
    simulator = Simulator(diagram, context)
    ApplySimulatorConfig(config, simulator)
    simulator.set_monitor(_watching(monitor))
    simulator.Initialize()
    start = simulator.get_context().get_time()
    pieces = 1 if progress is None else chunks
    for i in range(1, pieces + 1):
        with simulating():  # Ctrl-C: stop at the next step, raise KeyboardInterrupt here
            status = simulator.AdvanceTo(start + (horizon - start) * i / pieces)
        if progress is not None:
            progress(simulator.get_context().get_time(), horizon)
        if status.reason() == status.ReturnReason.kReachedTerminationCondition:
            break
    return simulator
