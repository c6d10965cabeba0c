"""The planar crane's controller and its simulated crane as two diagrams that talk over LCM
(issue 29; Drake's ``examples/hardware_sim`` pattern: the same controller runs against a
crane or against a simulated one over the same messages, ``realtime.messages``).

* ``build_crane_controller``: the sensors in (``SENSORS``), the delayed-feedback law (eqs
  5.4, 5.14, ``builders.parts.AddBoomReference``), its delay line (``DiscreteTimeDelay``),
  the safety layer (``realtime.supervisor``) and the boom's PID (``AddBoomPid``) with the
  supervisor's feed-forward, the luff torque (saturated) and the hold flag out
  (``COMMANDS``) every sample period: the controller half of
  ``builders.build_crane_diagram``'s PID crane, built from the same parts.
* ``build_crane_plant_sim``: the ship's motion, the boom-cargo plant
  (``AddShipMotion``, ``AddBoomCargoPlant``) and the luff drive as its PLC runs it
  (``AxisDrive``), the commands in, the sensors out every ``SENSORS.period``: the plant
  half, the hardware's stand-in.
* ``run_hil``: both in one process over ``memq://`` (or the URL given), each in its own
  simulator at a real-time rate, in two threads, started as the one diagram starts
  (``CraneDiagram.initial_context``: the boom on its reference, the holding torque (the one
  diagram's PID integral) as the supervisor's feed-forward, the delay line full, the
  controller already on its law); returns the simulated crane's record and the loop's
  figures (``HilResult``).

Each diagram carries its own ``LcmInterfaceSystem`` on the shared ``DrakeLcm``, which hands
the messages to the subscribers at each step.
"""

from __future__ import annotations

import math
import threading
import time
from dataclasses import dataclass

import numpy as np
from pydrake.lcm import DrakeLcm
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator
from pydrake.systems.framework import DiagramBuilder, LeafSystem
from pydrake.systems.lcm import LcmInterfaceSystem
from pydrake.systems.primitives import (
    Adder,
    Demultiplexer,
    LogVectorOutput,
    MatrixGain,
    Multiplexer,
    Saturation,
    TrajectorySource,
)
from pydrake.trajectories import PiecewisePolynomial

from cranedrake.builders.crane import BoomDrive, build_crane_diagram
from cranedrake.builders.parts import (
    AddBoomCargoPlant,
    AddBoomPid,
    AddBoomReference,
    AddCableDelay,
    AddShipMotion,
)
from cranedrake.params import Crane, DelayedFeedback, require
from cranedrake.realtime.messages import (
    COMMANDS,
    OPERATOR,
    PLANAR,
    SENSORS,
    AddChannelInput,
    AddChannelOutput,
    ChannelPublisher,
    MessageEncoder,
)
from cranedrake.realtime.supervisor import (
    Safety,
    Supervisor,
    crane_safety,
    running_state,
    start_state,
)


def check_lcm_url(url: str) -> None:
    """An LCM URL the loop may use: ``memq://`` (in-process: every test, benchmark and
    default example), or a ``udpm://`` URL that the user gives for their own network
    (README). Anything else is refused by name."""
    require(isinstance(url, str) and url.startswith(("memq://", "udpm://")), "lcm_url",
            "memq:// (in-process) or a udpm:// URL of your network", url)  # fmt: skip


class LoopClock(LeafSystem):
    """The wall-clock time of each of the controller's periodic ticks (its publish events
    every ``period``): the loop's period jitter."""

    def __init__(self, period: float):
        super().__init__()
        self.ticks: list[float] = []
        self.DeclarePeriodicPublishEvent(period, 0.0, self._tick)

    def _tick(self, context):
        self.ticks.append(time.perf_counter())


@dataclass
class ControllerDiagram:
    diagram: object
    delay: object
    pid: object
    clock: LoopClock
    supervisor: Supervisor
    status_log: object
    reference: object = None  # the law's reference output port

    def warm_up(self, context) -> None:
        """Load the law's compiled kernel before the real-time clock starts (loaded on the
        first tick, it would stall the loop: ``crane3d_loop.Controller3dDiagram.warm_up``)."""
        self.reference.Eval(self.reference.get_system().GetMyContextFromRoot(context))


def build_crane_controller(crane: Crane, feedback: DelayedFeedback, lcm, x0=None,
                           compiled: bool = True, command_period: float | None = None,
                           safety: Safety | None = None,
                           last_sensors=None) -> ControllerDiagram:  # fmt: skip
    """The controller (module docstring) on ``lcm`` (a ``DrakeLcm``), publishing every
    ``command_period`` [s] (default: the law's sample period), its law's reference through
    the safety layer (``realtime.supervisor``; ``safety`` None: ``crane_safety(crane)``) and
    its torque saturated at ``safety.luff_torque``. The operator's panel (``OPERATOR``:
    none yet, the law) feeds the supervisor's ``operator`` input; its ``status`` is the
    diagram's output port. ``last_sensors``: the sensor fields it reads until the first
    message arrives (a controller that was already running, ``run_hil``); None: the boom at
    its nominal angle, everything else 0."""
    period = feedback.sample_period if command_period is None else command_period
    builder = DiagramBuilder()
    builder.AddSystem(LcmInterfaceSystem(lcm))
    beta0 = crane.boom.luff_angle
    rest = np.zeros(SENSORS.size)
    rest[PLANAR.encoder("luff")] = beta0
    if last_sensors is not None:
        rest = np.asarray(last_sensors, dtype=float)
    sensors = AddChannelInput(builder, lcm, SENSORS, rest)
    split = builder.AddNamedSystem("sensor_fields", Demultiplexer([3, 2, 3, 3, 1]))
    builder.Connect(sensors.GetOutputPort("value"), split.get_input_port())
    # the law reads the roll and the sway as [value, rate, acceleration]
    motion = {"roll": split.get_output_port(2), "sway": split.get_output_port(3)}
    law, reference = AddBoomReference(builder, crane, feedback, motion["roll"], x0, compiled,
                                      motion["sway"])  # fmt: skip
    delay = AddCableDelay(builder, feedback, split.get_output_port(0), law)
    safety = crane_safety(crane) if safety is None else safety
    guard = builder.AddNamedSystem(
        "supervisor",
        Supervisor(safety, feedback.sample_period, crane.boom.luff_angle, feedback.delay),
    )
    builder.Connect(reference, guard.GetInputPort("law_reference"))
    builder.Connect(split.get_output_port(1), guard.GetInputPort("boom"))
    builder.Connect(sensors.GetOutputPort("received"), guard.GetInputPort("received"))
    builder.Connect(sensors.GetOutputPort("value"), guard.GetInputPort("sensors"))
    panel = AddChannelInput(builder, lcm, OPERATOR, [0.0, beta0])
    builder.Connect(panel.GetOutputPort("value"), guard.GetInputPort("operator"))
    builder.ExportOutput(guard.GetOutputPort("status"), "status")
    pid = AddBoomPid(builder, crane.pid, guard.GetOutputPort("reference"), split.get_output_port(1))
    torque = builder.AddNamedSystem(
        "luff_torque_limit", Saturation([-safety.luff_torque], [safety.luff_torque])
    )
    total = builder.AddNamedSystem("luff_torque_demand", Adder(2, 1))
    builder.Connect(pid.get_output_port_control(), total.get_input_port(0))
    builder.Connect(pid.get_output_port_control(), guard.GetInputPort("pid_torque"))
    builder.Connect(guard.GetOutputPort("feedforward"), total.get_input_port(1))
    builder.Connect(total.get_output_port(), torque.get_input_port())
    stamp = builder.AddNamedSystem("sensor_time", MatrixGain(np.array([[1.0, 0.0]])))
    builder.Connect(sensors.GetOutputPort("received"), stamp.get_input_port())
    command = builder.AddNamedSystem("command_fields", Multiplexer([1, 1, 1]))
    builder.Connect(torque.get_output_port(), command.get_input_port(0))
    builder.Connect(stamp.get_output_port(), command.get_input_port(1))
    builder.Connect(guard.GetOutputPort("hold"), command.get_input_port(2))
    AddChannelOutput(builder, lcm, COMMANDS, command.get_output_port(), period)
    clock = builder.AddNamedSystem("loop_clock", LoopClock(period))
    status_log = LogVectorOutput(guard.GetOutputPort("status"), builder, period)
    diagram = builder.Build()
    diagram.set_name("crane_controller")
    return ControllerDiagram(diagram, delay, pid, clock, guard, status_log, reference)


class AxisDrive(LeafSystem):
    """A crane's drive as its PLC runs it (the simulated crane's side of the commands): the
    commanded torque while the command's hold flag is 0 (``torque0`` before any command);
    from the first cycle with the flag 1, the axis held where it is then on the drive's own
    encoder, tau = tau_0 + k_p (x_h - x) - k_d x' (tau_0 the last torque commanded before the
    hold: it carried the load), until the flag is 0 again. ASSUMPTION: the drive's brake as a
    stiff local position loop with the axis PID's P and D gains (``pid``), its cycle
    ``period``. ``commands`` is the command channel, ``torque`` and ``hold`` the indices of
    this drive's fields in it (the planar crane's luff drive by default). Doubles only
    (outside every linearised loop).

    Input ports: ``command`` (the command channel's fields), ``boom`` [x, x'] (the drive's
    encoder). Output port: ``torque`` [N m]."""

    def __init__(self, pid, period: float, torque0: float = 0.0, commands=COMMANDS,
                 torque: int = 0, hold: int = 2):  # fmt: skip
        super().__init__()
        self.kp, self.kd = float(pid.kp), float(pid.kd)
        self.fields = (int(torque), int(hold))
        self.command_input = self.DeclareVectorInputPort("command", commands.size)
        self.boom_input = self.DeclareVectorInputPort("boom", 2)
        # [holding (0/1), x_h, tau_0]: tau_0 from ``torque0`` until a command comes
        self._state = self.DeclareDiscreteState([0.0, 0.0, float(torque0)])
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)
        self.DeclareVectorOutputPort("torque", 1, self._torque)

    def _update(self, context, state):
        x = context.get_discrete_state(self._state).CopyToVector()
        cmd = self.command_input.Eval(context)
        torque, hold = cmd[self.fields[0]], cmd[self.fields[1]]
        if hold > 0.5 and x[0] < 0.5:
            x[:] = (1.0, self.boom_input.Eval(context)[0], x[2])
        elif hold <= 0.5:
            x[:] = (0.0, x[1], torque)
        state.get_mutable_vector(self._state).SetFromVector(x)

    def _torque(self, context, output):
        x = context.get_discrete_state(self._state).get_value()
        cmd = self.command_input.Eval(context)
        if cmd[self.fields[1]] <= 0.5:
            output.SetFromVector([cmd[self.fields[0]]])
            return
        angle, rate = self.boom_input.Eval(context)
        held = x[1] if x[0] > 0.5 else angle  # latched at its first cycle, here until then
        output.SetFromVector([x[2] + self.kp * (held - angle) - self.kd * rate])


@dataclass
class PlantSimDiagram:
    """A simulated crane (``build_crane_plant_sim``, ``crane3d_loop.build_crane3d_plant_sim``)."""

    diagram: object
    plant: object
    logs: dict
    mru: object | None = None  # its systems.MotionReferenceUnit (None: exact motion)

    def sensors(self, context) -> np.ndarray:
        """The sensor fields it publishes in ``context`` (the root's)."""
        fields = self.diagram.GetSubsystemByName("sensor_fields")
        return fields.get_output_port().Eval(fields.GetMyContextFromRoot(context))

    def warm_up(self, context) -> None:
        """Load the plant's compiled kernels (its derivatives and its sensors' outputs) before
        the real-time clock starts: a first step that loads them would fall behind real time,
        and the controller's watchdog would see a silence."""
        self.diagram.EvalTimeDerivatives(context)
        self.sensors(context)


def AddOperatorPanel(builder, lcm, moves, period: float = 0.1, channel=OPERATOR):
    """An operator's panel on ``lcm``: ``moves`` [(t, manual, angle...), ...] (times
    increasing; the planar ``OPERATOR``'s (t, manual, beta_operator), the 3-D crane's
    ``OPERATOR_3D``'s (t, manual, sigma_operator, beta_operator)) held from each time on,
    published as ``channel`` every ``period`` [s] from the first move (a stand-in for the
    crane's panel in tests and examples)."""
    moves = [tuple(float(v) for v in m) for m in moves]
    fields = ", ".join(channel.fields)
    require(len(moves) >= 1 and all(len(m) == 1 + channel.size for m in moves)
            and all(b[0] > a[0] for a, b in zip(moves, moves[1:])), "operator moves",
            f"[(t, {fields}), ...] with increasing t", moves)  # fmt: skip
    times = [m[0] for m in moves] + [moves[-1][0] + 1.0]
    values = np.array([m[1:] for m in moves] + [moves[-1][1:]]).T
    source = builder.AddNamedSystem(
        "operator_panel", TrajectorySource(PiecewisePolynomial.ZeroOrderHold(times, values))
    )
    encoder = builder.AddNamedSystem("operator_encoder", MessageEncoder(channel))
    builder.Connect(source.get_output_port(), encoder.get_input_port())
    before = [(0.0, times[0])] if times[0] > 0 else []  # nothing said before the first move
    pub = builder.AddNamedSystem(
        "operator_publisher", ChannelPublisher(channel, lcm, period, before)
    )
    builder.Connect(encoder.get_output_port(), pub.get_input_port())
    return pub


def build_crane_plant_sim(crane: Crane, motion, lcm, holding_torque: float = 0.0,
                          compiled: bool = True, sensor_period: float = SENSORS.period,
                          silent=(), operator=()) -> PlantSimDiagram:  # fmt: skip
    """The simulated crane (module docstring) on ``lcm``: ``motion`` as
    ``AddShipMotion`` takes it; ``holding_torque`` [N m] until the first command arrives;
    its sensors every ``sensor_period`` [s], except within the ``silent`` intervals
    [(start, end), ...] (a sensor bridge that stops: the watchdog's test); with ``operator``
    moves, an operator's panel beside it (``AddOperatorPanel``)."""
    builder = DiagramBuilder()
    builder.AddSystem(LcmInterfaceSystem(lcm))
    ship = AddShipMotion(builder, motion)
    plant = AddBoomCargoPlant(builder, crane, ship, compiled=compiled)
    commands = AddChannelInput(builder, lcm, COMMANDS, [holding_torque, 0.0, 0.0])
    drive = builder.AddNamedSystem(
        "luff_drive", AxisDrive(crane.pid, sensor_period, holding_torque)
    )
    builder.Connect(commands.GetOutputPort("value"), drive.GetInputPort("command"))
    builder.Connect(plant.boom_state_output, drive.GetInputPort("boom"))
    builder.Connect(drive.GetOutputPort("torque"), plant.torque_input)
    fields = builder.AddNamedSystem("sensor_fields", Multiplexer([3, 2, 3, 3, 1]))
    builder.Connect(plant.cable_output, fields.get_input_port(0))
    builder.Connect(plant.boom_state_output, fields.get_input_port(1))
    builder.Connect(ship.roll_output, fields.get_input_port(2))
    builder.Connect(ship.sway_output, fields.get_input_port(3))
    builder.Connect(drive.GetOutputPort("torque"), fields.get_input_port(4))
    AddChannelOutput(builder, lcm, SENSORS, fields.get_output_port(), sensor_period, silent)
    if operator:
        AddOperatorPanel(builder, lcm, operator)
    logs = {
        "cable": LogVectorOutput(plant.cable_output, builder, sensor_period),
        "boom": LogVectorOutput(plant.boom_state_output, builder, sensor_period),
        "command": LogVectorOutput(commands.GetOutputPort("value"), builder, sensor_period),
        "torque": LogVectorOutput(drive.GetOutputPort("torque"), builder, sensor_period),
        "received": LogVectorOutput(commands.GetOutputPort("received"), builder, sensor_period),
    }
    diagram = builder.Build()
    diagram.set_name("crane_plant_sim")
    return PlantSimDiagram(diagram, plant, logs)


@dataclass
class HilResult:
    """A hardware-in-the-loop run: the simulated crane's ``t``, ``theta``, ``beta`` (every
    sensor period), the commands' ``latency`` [s] (each command's publication time less the
    timestamp of the sensor message it was computed from), the controller's tick times (wall clock),
    and each simulator's achieved real-time rate."""

    t: np.ndarray
    theta: np.ndarray
    beta: np.ndarray
    latency: np.ndarray
    ticks: np.ndarray
    rate_achieved: dict
    status_t: np.ndarray  # the controller's supervisor, every command period
    status: np.ndarray  # (5, n): ``Supervisor``'s status (the 3-D crane's: its luff's)
    phi: np.ndarray | None = None  # the 3-D crane's out-of-plane angle (crane3d_loop)
    sigma: np.ndarray | None = None  # ... its slew angle
    slew_status: np.ndarray | None = None  # ... its slew supervisor's status
    torques: dict | None = None  # {axis: the torque its drive applied [N m]} at ``t``

    def modes(self) -> np.ndarray:
        """The supervisor's mode at each ``status_t`` (``supervisor.MODES``' indices)."""
        return self.status[0].astype(int)

    def hold_after(self, silent_from: float, sensor_period: float = SENSORS.period) -> float:
        """The time [s] from the last sensor message before ``silent_from`` (the sensors
        published every ``sensor_period`` from 0) to the controller's safe hold (nan: no
        hold)."""
        held = self.status[2][np.isfinite(self.status[2]) & (self.status[2] >= silent_from)]
        if held.size == 0:
            return float("nan")
        last = math.ceil(silent_from / sensor_period - 1e-9) * sensor_period - sensor_period
        return float(held.min() - last)

    def jitter_ms(self, period: float) -> dict:
        """The loop's period error |dt - period| [ms]: median and 99th percentile."""
        err = np.abs(np.diff(self.ticks) - period) * 1e3
        return {"median": float(np.median(err)), "p99": float(np.percentile(err, 99))}


def run_hil(crane: Crane, motion, feedback: DelayedFeedback, horizon: float,
            realtime_rate: float = 1.0, lcm_url: str = "memq://",
            sensor_period: float = SENSORS.period, command_period: float | None = None,
            safety: Safety | None = None, silent=(), log=None,
            running: bool = True, operator=()) -> HilResult:  # fmt: skip
    """The controller and the simulated crane together (module docstring) for ``horizon``
    seconds, each at ``realtime_rate``; the sensors every ``sensor_period`` except within the
    ``silent`` intervals, the commands every ``command_period`` (default: the law's sample
    period), the controller's safety layer ``safety`` (None: ``crane_safety(crane)`` at the
    sensors' period; another sensor period than the sensors' is refused).
    ``log``: a ``realtime.message_log.MessageLog`` to record every message on the bus.
    ``operator``: an operator's panel's moves (``AddOperatorPanel``).
    ``running``: the controller is already on the law at t = 0, as the one diagram's is
    (``supervisor.running_state``); False: it starts waiting for the first sensor message,
    checks it and ramps onto the law (``supervisor.start_state``)."""
    require(np.isfinite(horizon) and 0 < horizon <= 3600, "horizon", "in (0, 3600] s", horizon)
    require(np.isfinite(realtime_rate) and 0 < realtime_rate <= 10, "realtime_rate",
            "in (0, 10]", realtime_rate)  # fmt: skip
    check_lcm_url(lcm_url)
    safety = crane_safety(crane, sensor_period=sensor_period) if safety is None else safety
    safety.check_sensor_period(sensor_period)
    one = build_crane_diagram(crane, motion, feedback, BoomDrive.PID)
    start = one.initial_context()
    lcm = DrakeLcm(lcm_url)
    pid_state = one.pid.GetMyContextFromRoot(start).get_continuous_state_vector().CopyToVector()
    holding = float(crane.pid.ki * pid_state[0]) if pid_state.size else 0.0
    if log is not None:
        log.attach(lcm)
    crane_sim = build_crane_plant_sim(crane, motion, lcm, holding,
                                      sensor_period=sensor_period, silent=silent,
                                      operator=operator)  # fmt: skip
    sim_p = Simulator(crane_sim.diagram)
    ctx_p = sim_p.get_mutable_context()
    crane_sim.plant.GetMyMutableContextFromRoot(ctx_p).SetContinuousState(
        one.plant.GetMyContextFromRoot(start).get_continuous_state_vector().CopyToVector()
    )
    # the controller was running: until the first message it has the crane's sensors at t = 0
    ctrl = build_crane_controller(crane, feedback, lcm, command_period=command_period,
                                  safety=safety,
                                  last_sensors=crane_sim.sensors(ctx_p))  # fmt: skip
    sim_c = Simulator(ctrl.diagram)
    ctx_c = sim_c.get_mutable_context()
    # the supervisor starts from the boom's reference, as the one diagram's boom does
    beta0 = one.plant.boom_state_output.Eval(one.plant.GetMyContextFromRoot(start))[0]
    first = running_state(beta0, holding) if running else start_state(beta0)
    ctrl.supervisor.GetMyMutableContextFromRoot(ctx_c).SetDiscreteState(first)
    ctrl.delay.GetMyMutableContextFromRoot(ctx_c).SetDiscreteState(
        0, one.delay.GetMyContextFromRoot(start).get_discrete_state(0).CopyToVector()
    )
    # the one diagram's integral (the holding torque) as the supervisor's feed-forward
    ctrl.pid.GetMyMutableContextFromRoot(ctx_c).SetContinuousState(np.zeros_like(pid_state))
    rates = run_together({"controller": sim_c, "crane": sim_p}, horizon, realtime_rate,
                         one.default_config())  # fmt: skip
    data = {k: log.FindLog(ctx_p) for k, log in crane_sim.logs.items()}
    status = ctrl.status_log.FindLog(ctx_c)
    return HilResult(
        t=data["cable"].sample_times(), theta=data["cable"].data()[0],
        beta=data["boom"].data()[0],
        latency=sent_latency(data["received"].data(),
                             data["command"].data()[COMMANDS.fields.index("sensor_time")]),
        ticks=np.array(ctrl.clock.ticks), rate_achieved=rates,
        status_t=status.sample_times(), status=status.data(),
        torques={"luff": data["torque"].data()[0]},
    )  # fmt: skip


def run_together(sims: dict, horizon: float, realtime_rate: float, config) -> dict:
    """Advance each of ``sims`` {name: Simulator} to ``horizon`` in its own thread, each with
    ``config`` (one ``SimulatorConfig``, or {name: config}) and paced at ``realtime_rate``;
    returns each one's achieved real-time rate (the first error in either, raised after both
    have stopped)."""
    rates, errors = {}, []
    for name, sim in sims.items():
        ApplySimulatorConfig(config[name] if isinstance(config, dict) else config, sim)
        sim.set_target_realtime_rate(realtime_rate)
        sim.Initialize()

    def advance(name, sim):
        try:
            wall = time.perf_counter()
            sim.AdvanceTo(horizon)
            rates[name] = horizon / (time.perf_counter() - wall)
        except Exception as exc:  # noqa: BLE001 - reported after the join
            errors.append(exc)

    threads = [threading.Thread(target=advance, args=item) for item in sims.items()]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    if errors:
        raise errors[0]
    return rates


def sent_latency(received, sensor_time) -> np.ndarray:
    """Per command the crane received (``received``: the decoder's log [publication time,
    arrived]), its publication time less the timestamp of the sensor message it was computed
    from (``sensor_time``, the commands' field, logged alongside) [s]."""
    arrived = received[1] > 0.5
    sent, measured = received[0][arrived], np.asarray(sensor_time)[arrived]
    first = np.r_[True, np.diff(sent) != 0]
    return (sent - measured)[first]
