"""The 3-D crane's controller and its simulated crane as two diagrams that talk over LCM
(issue 29; the planar crane's are ``realtime.crane_loop``, and this module follows it part for
part), on the 3-D crane's message set (``realtime.messages.CRANE3D``).

* ``build_crane3d_controller``: the sensors in (``SENSORS_3D``), the two delayed-feedback
  laws in three dimensions (``SwingFeedbackLaw3d``, eqs 5.4, 5.12-5.14 in 3-D) reading the
  motion reference unit's six motions and the hoist's length, their delay lines
  (``builders.crane3d.AddSwingDelay``: tau, or tau sqrt(l / l_0) while the hoist moves), one
  safety layer per drive (``realtime.supervisor.Supervisor`` on the slew and on the luff,
  each with its limits, both on the same sensor messages), each drive's rate limiter and PID
  (``builders.crane3d_parts.AddDrive``, with the supervisor's feed-forward and the torque
  limit), the two torques and the two hold flags out (``COMMANDS_3D``) every period: the
  controller half of ``builders.build_crane3d_diagram``, built from its parts.
* ``build_crane3d_plant_sim``: the ship's motion, the 3-D crane (``Crane3dPlant``), the
  operator's hoist moves, the motion reference unit when the scenario has one, the wind, and
  both drives as the PLC runs them (``crane_loop.AxisDrive``): the hardware's stand-in.
* ``run_hil3d``: both in one process, each in its own simulator at a real-time rate, started
  as the one diagram starts (``Crane3dDiagram.initial_context``), as ``crane_loop.run_hil``.

The operator's slew and luff stay at the crane's start angles under the law (the law's
commands): a scenario with slew or luff moves is not run over the bus (``cranedrake`` says
so); the hoist's moves are the crane's, and the controller reads the length from the
winch's encoder. The saturation-aware rate limiter (``SwingFeedback.saturation_aware``) is
not built here: its feedback part would bypass the safety layer.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.lcm import DrakeLcm
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.lcm import LcmInterfaceSystem
from pydrake.systems.primitives import (
    Adder,
    ConstantVectorSource,
    Demultiplexer,
    LogVectorOutput,
    MatrixGain,
    Multiplexer,
    PassThrough,
    Saturation,
)

from cranedrake.builders.crane3d import (
    AddSwingDelay,
    OperatorCommands,
    build_crane3d_diagram,
)
from cranedrake.builders.crane3d_parts import AddDrive
from cranedrake.builders.operator import AddOperatorProfile
from cranedrake.builders.parts import (
    AddMotionReferenceUnit,
    AddShipMotion,
    fill_delay_line,
    simulator_config,
    start_mru,
)
from cranedrake.params import Cargo, require
from cranedrake.params.crane3d import Crane3d, SwingFeedback
from cranedrake.realtime.crane_loop import (
    AddOperatorPanel,
    AxisDrive,
    HilResult,
    LoopClock,
    PlantSimDiagram,
    check_lcm_url,
    run_together,
    sent_latency,
)
from cranedrake.realtime.messages import (
    COMMANDS_3D,
    CRANE3D,
    OPERATOR_3D,
    SENSORS_3D,
    AddChannelInput,
    AddChannelOutput,
)
from cranedrake.realtime.supervisor import (
    Safety,
    Supervisor,
    crane_safety,
    running_state,
)
from cranedrake.seas.wind import AddWind
from cranedrake.systems.crane3d_plant import SHIP_PORTS, Crane3dPlant, holding_torques_3d
from cranedrake.systems.swing_feedback3d import SwingFeedbackLaw3d

#: The sensor channel's blocks, in its order: the cable in and out of the plane, the slew and
#: luff encoders, the hoist, the six motions, the two drives' torques.
_BLOCKS = [3, 3, 2, 2, 3] + [3] * len(SHIP_PORTS) + [1, 1]
_THETA, _PHI, _SLEW, _LUFF, _HOIST = range(5)
_AXES = {"slew": _SLEW, "luff": _LUFF}


def crane3d_safety(crane: Crane3d, **changes) -> Safety:
    """A 3-D crane's safety settings: the planar crane's (``crane_safety``) with the 3-D
    crane's own drive limits (``params.ActuatorLimits``: each axis's rate and torque, where
    finite) and ``changes``."""
    lim = crane.limits
    base = dict(slew_rate=lim.slew_rate, slew_torque=lim.slew_torque)
    for key in ("luff_rate", "luff_torque"):
        if np.isfinite(getattr(lim, key)):
            base[key] = getattr(lim, key)
    return crane_safety(crane.crane, **{**base, **changes})


def check_realtime_3d(swing: SwingFeedback | None, operator: OperatorCommands | None) -> None:
    """What the 3-D crane's bus carries (module docstring): a law, no slew or luff moves, and
    the plain rate limiters; anything else refused by name."""
    require(isinstance(swing, SwingFeedback), "swing", "the 3-D crane's laws (a SwingFeedback)",
            swing)  # fmt: skip
    require(not swing.saturation_aware, "saturation_aware",
            "false over the bus (its feedback part would bypass the safety layer)",
            swing.saturation_aware)  # fmt: skip
    if operator is not None:
        check_operator_3d(operator)


def check_operator_3d(operator: OperatorCommands) -> None:
    """No slew or luff moves over the bus (module docstring), refused by name."""
    require(not operator.slew and not operator.luff, "operator slew and luff moves",
            "none over the bus (the law's commands are the start angles; the operator takes "
            "the boom on the panel, OPERATOR_3D)", (len(operator.slew), len(operator.luff)),
            "operator")  # fmt: skip


@dataclass
class Controller3dDiagram:
    diagram: object
    law: object  # SwingFeedbackLaw3d
    delays: dict  # {"luff": ..., "slew": ...}: the planes with a law
    drives: dict  # {"slew": DrivePorts, "luff": DrivePorts}
    supervisors: dict  # {"slew": Supervisor, "luff": Supervisor}
    clock: LoopClock
    status_logs: dict
    period: float  # its command period [s]

    def config(self):
        """Its integrators (the PIDs' and the rate limiters') stepped at fixed RK3 steps of
        the command period, as a discrete controller steps them. Error control, with the
        rate limiters' saturations switching while the cargo swings, took steps so small
        that the loop fell behind real time (achieved 0.98, a 43 ms stall, the watchdog's
        hold). Against the one diagram at a quarter of real time the fixed steps differ no
        more than error control did (0.014 % and 0.11 % of the swing's peak in and out of the
        plane at 10 ms commands, halving at 5 ms; two, four steps a period: the same)."""
        return simulator_config("runge_kutta3", self.period, None)

    def warm_up(self, context) -> None:
        """Load the law's compiled kernel (numba) before the real-time clock starts: loaded
        on the first tick, it would stall the loop (and, in one process, the crane's)."""
        self.law.references_output.Eval(self.law.GetMyContextFromRoot(context))


def build_crane3d_controller(crane: Crane3d, swing: SwingFeedback, lcm,
                             command_period: float | None = None,
                             safety: Safety | None = None,
                             last_sensors=None) -> Controller3dDiagram:  # fmt: skip
    """The 3-D crane's controller (module docstring) on ``lcm`` (a ``DrakeLcm``), publishing
    every ``command_period`` [s] (default: the finest of the laws' sample periods) through
    the safety layer ``safety`` (None: ``crane3d_safety(crane)``). ``last_sensors``: the
    sensor fields it reads until the first message arrives (a controller that was already
    running, ``run_hil3d``); None: the crane at rest at its start angles. The diagram's output
    ports ``slew_status`` and ``luff_status`` are the supervisors' status."""
    check_realtime_3d(swing, None)
    planes = {p: getattr(swing, p) for p in ("luff", "slew") if getattr(swing, p) is not None}
    period = min(f.sample_period for f in planes.values())
    period = period if command_period is None else command_period
    safety = crane3d_safety(crane) if safety is None else safety
    cargo, boom = crane.crane.cargo, crane.crane.boom
    start = {"slew": crane.slew_angle, "luff": boom.luff_angle}
    builder = DiagramBuilder()
    builder.AddSystem(LcmInterfaceSystem(lcm))
    rest = np.zeros(SENSORS_3D.size)
    rest[CRANE3D.encoder("slew")], rest[CRANE3D.encoder("luff")] = start["slew"], start["luff"]
    rest[SENSORS_3D.fields.index("l")] = cargo.cable_length
    if last_sensors is not None:
        rest = np.asarray(last_sensors, dtype=float)
    sensors = AddChannelInput(builder, lcm, SENSORS_3D, rest)
    split = builder.AddNamedSystem("sensor_fields", Demultiplexer(_BLOCKS))
    builder.Connect(sensors.GetOutputPort("value"), split.get_input_port())
    law = builder.AddNamedSystem("swing_feedback_law", SwingFeedbackLaw3d(crane, swing))
    for i, name in enumerate(SHIP_PORTS):
        builder.Connect(split.get_output_port(5 + i), law.GetInputPort(name))
    hoist = split.get_output_port(_HOIST)
    builder.Connect(hoist, law.hoist_input)
    for axis, port in (("slew", law.slew_command_input), ("luff", law.luff_command_input)):
        held = builder.AddNamedSystem(
            f"{axis}_operator_command", ConstantVectorSource([start[axis], 0.0, 0.0])
        )
        builder.Connect(held.get_output_port(), port)
    delays = {}
    for plane, signal, delayed in (
        ("luff", split.get_output_port(_THETA), law.delayed_cable_input),
        ("slew", split.get_output_port(_PHI), law.delayed_out_of_plane_input),
    ):
        if plane not in planes:
            zero = builder.AddNamedSystem(f"{plane}_unused", ConstantVectorSource(np.zeros(3)))
            builder.Connect(zero.get_output_port(), delayed)
            continue
        delays[plane] = AddSwingDelay(builder, plane, planes[plane], signal, delayed,
                                      hoist if swing.scale_delay_with_period else None,
                                      cargo.cable_length, Cargo.MAX_CABLE_LENGTH)  # fmt: skip
    refs = builder.AddNamedSystem("references", Demultiplexer([3, 3]))
    builder.Connect(law.references_output, refs.get_input_port())
    panel = AddChannelInput(builder, lcm, OPERATOR_3D, [0.0, start["slew"], start["luff"]])
    # the laws are taken up once their delay lines hold no sample of a silence: the longest
    refill = max(f.delay for f in planes.values())
    gain = 5.0 * cargo.natural_frequency  # the one diagram's rate limiter's pull (its default)
    commands = builder.AddNamedSystem("command_fields", Multiplexer([1, 1, 1, 1, 1]))
    supervisors, drives, status_logs = {}, {}, {}
    pids = {"slew": crane.slew.pid, "luff": crane.crane.pid}
    rates = {"slew": crane.limits.slew_rate, "luff": crane.limits.luff_rate}
    for i, axis in enumerate(("slew", "luff")):
        guard = builder.AddNamedSystem(
            f"{axis}_supervisor", Supervisor(safety, period, start[axis], refill, axis, SENSORS_3D)
        )
        builder.Connect(refs.get_output_port(i), guard.GetInputPort("law_reference"))
        encoder = split.get_output_port(_AXES[axis])
        builder.Connect(encoder, guard.GetInputPort("boom"))
        builder.Connect(sensors.GetOutputPort("received"), guard.GetInputPort("received"))
        builder.Connect(sensors.GetOutputPort("value"), guard.GetInputPort("sensors"))
        pick = np.zeros((2, OPERATOR_3D.size))
        pick[0, 0] = pick[1, CRANE3D.operator_angle(axis)] = 1.0
        choice = builder.AddNamedSystem(f"{axis}_operator", MatrixGain(pick))
        builder.Connect(panel.GetOutputPort("value"), choice.get_input_port())
        builder.Connect(choice.get_output_port(), guard.GetInputPort("operator"))
        limit = safety.torque(axis)
        total = builder.AddNamedSystem(f"{axis}_torque_demand", Adder(2, 1))
        pid_torque = builder.AddNamedSystem(f"{axis}_pid_torque", PassThrough(1))
        drives[axis] = AddDrive(builder, axis, pids[axis], rates[axis], limit, gain,
                                guard.GetOutputPort("reference"), encoder,
                                pid_torque.get_input_port())  # fmt: skip
        builder.Connect(pid_torque.get_output_port(), total.get_input_port(0))
        builder.Connect(pid_torque.get_output_port(), guard.GetInputPort("pid_torque"))
        builder.Connect(guard.GetOutputPort("feedforward"), total.get_input_port(1))
        if drives[axis].limiter is not None:  # its limited reference starts at the start angle
            drives[axis].limiter.set_default_integral_value([start[axis]])
        clip = builder.AddNamedSystem(f"{axis}_command_limit", Saturation([-limit], [limit]))
        builder.Connect(total.get_output_port(), clip.get_input_port())
        builder.Connect(clip.get_output_port(), commands.get_input_port(CRANE3D.torque(axis)))
        builder.Connect(guard.GetOutputPort("hold"), commands.get_input_port(CRANE3D.hold(axis)))
        builder.ExportOutput(guard.GetOutputPort("status"), f"{axis}_status")
        status_logs[axis] = LogVectorOutput(guard.GetOutputPort("status"), builder, period)
        supervisors[axis] = guard
    stamp = builder.AddNamedSystem("sensor_time", MatrixGain(np.array([[1.0, 0.0]])))
    builder.Connect(sensors.GetOutputPort("received"), stamp.get_input_port())
    builder.Connect(stamp.get_output_port(),
                    commands.get_input_port(COMMANDS_3D.fields.index("sensor_time")))  # fmt: skip
    AddChannelOutput(builder, lcm, COMMANDS_3D, commands.get_output_port(), period)
    clock = builder.AddNamedSystem("loop_clock", LoopClock(period))
    diagram = builder.Build()
    diagram.set_name("crane3d_controller")
    return Controller3dDiagram(diagram, law, delays, drives, supervisors, clock, status_logs,
                               period)  # fmt: skip


def build_crane3d_plant_sim(crane: Crane3d, motion, lcm, holding=(0.0, 0.0),
                            operator: OperatorCommands | None = None, mru=None, wind=None,
                            sensor_period: float = SENSORS_3D.period, silent=(),
                            panel=()) -> PlantSimDiagram:  # fmt: skip
    """The simulated 3-D crane (module docstring) on ``lcm``: ``motion`` as
    ``AddShipMotion`` takes it, the ``operator``'s hoist moves, the ship's motion as ``mru``
    measures it (None: exactly), the ``wind`` at the cargo (None: still air); ``holding``
    (slew, luff) [N m] until the first command arrives; its sensors every ``sensor_period``
    [s] except within the ``silent`` intervals; with ``panel`` moves an operator's panel
    beside it (``crane_loop.AddOperatorPanel`` on ``OPERATOR_3D``: (t, manual,
    sigma_operator, beta_operator))."""
    operator = OperatorCommands() if operator is None else operator
    check_operator_3d(operator)
    cargo = crane.crane.cargo
    builder = DiagramBuilder()
    builder.AddSystem(LcmInterfaceSystem(lcm))
    ship = AddShipMotion(builder, motion)
    plant = builder.AddNamedSystem("crane3d_plant", Crane3dPlant(crane))
    for name in SHIP_PORTS:
        builder.Connect(getattr(ship, f"{name}_output"), plant.GetInputPort(name))
    operator.check_hoist(cargo.cable_length)
    hoist = AddOperatorProfile(builder, "hoist", cargo.cable_length, operator.hoist)
    builder.Connect(hoist, plant.hoist_input)
    if wind is not None:
        builder.Connect(AddWind(builder, wind), plant.wind_input)
    commands = AddChannelInput(builder, lcm, COMMANDS_3D, [holding[0], holding[1], 0.0, 0.0, 0.0])
    pids = {"slew": crane.slew.pid, "luff": crane.crane.pid}
    encoders = {"slew": plant.slew_state_output, "luff": plant.boom_state_output}
    inputs = {"slew": plant.slew_torque_input, "luff": plant.luff_torque_input}
    torques = {}
    for i, axis in enumerate(("slew", "luff")):
        drive = builder.AddNamedSystem(
            f"{axis}_drive",
            AxisDrive(
                pids[axis],
                sensor_period,
                holding[i],
                COMMANDS_3D,
                CRANE3D.torque(axis),
                CRANE3D.hold(axis),
            ),  # fmt: skip
        )
        builder.Connect(commands.GetOutputPort("value"), drive.GetInputPort("command"))
        builder.Connect(encoders[axis], drive.GetInputPort("boom"))
        builder.Connect(drive.GetOutputPort("torque"), inputs[axis])
        torques[axis] = drive.GetOutputPort("torque")
    unit, measured = AddMotionReferenceUnit(builder, mru, ship, SHIP_PORTS)
    fields = builder.AddNamedSystem("sensor_fields", Multiplexer(_BLOCKS))
    for i, port in enumerate(
        [plant.cable_output, plant.cable_out_of_plane_output, plant.slew_state_output,
         plant.boom_state_output, hoist] + [measured[n] for n in SHIP_PORTS]
        + [torques["slew"], torques["luff"]]
    ):  # fmt: skip
        builder.Connect(port, fields.get_input_port(i))
    AddChannelOutput(builder, lcm, SENSORS_3D, fields.get_output_port(), sensor_period, silent)
    if panel:
        AddOperatorPanel(builder, lcm, panel, channel=OPERATOR_3D)
    logs = {
        "cable": LogVectorOutput(plant.cable_output, builder, sensor_period),
        "cable_out_of_plane": LogVectorOutput(
            plant.cable_out_of_plane_output, builder, sensor_period
        ),  # fmt: skip
        "slew": LogVectorOutput(plant.slew_state_output, builder, sensor_period),
        "boom": LogVectorOutput(plant.boom_state_output, builder, sensor_period),
        "command": LogVectorOutput(commands.GetOutputPort("value"), builder, sensor_period),
        "received": LogVectorOutput(commands.GetOutputPort("received"), builder, sensor_period),
    }
    for axis, port in torques.items():
        logs[f"{axis}_torque"] = LogVectorOutput(port, builder, sensor_period)
    diagram = builder.Build()
    diagram.set_name("crane3d_plant_sim")
    return PlantSimDiagram(diagram, plant, logs, unit)


def run_hil3d(crane: Crane3d, motion, swing: SwingFeedback, horizon: float,
              operator: OperatorCommands | None = None, mru=None, wind=None,
              theta0: float = 0.0, phi0: float = 0.0, realtime_rate: float = 1.0,
              lcm_url: str = "memq://", sensor_period: float = SENSORS_3D.period,
              command_period: float | None = None, safety: Safety | None = None, silent=(),
              log=None, panel=()) -> HilResult:  # fmt: skip
    """The 3-D crane's controller and its simulated crane together (module docstring) for
    ``horizon`` seconds, as ``crane_loop.run_hil``: the one diagram's start
    (``build_crane3d_diagram(...).initial_context(theta0, phi0)``: the boom on its
    references, the delay lines full, the rate limiters at the references and the PIDs'
    integrals at the holding torques) copied into both halves, the controller already on its
    laws. The result's ``theta``, ``beta`` and ``status`` are the luff's; ``phi``, ``sigma``
    and ``slew_status`` the slew's."""
    require(np.isfinite(horizon) and 0 < horizon <= 3600, "horizon", "in (0, 3600] s", horizon)
    require(np.isfinite(realtime_rate) and 0 < realtime_rate <= 10, "realtime_rate",
            "in (0, 10]", realtime_rate)  # fmt: skip
    check_lcm_url(lcm_url)
    check_realtime_3d(swing, operator)
    safety = crane3d_safety(crane, sensor_period=sensor_period) if safety is None else safety
    safety.check_sensor_period(sensor_period)
    one = build_crane3d_diagram(crane, motion, swing, operator, mru=mru, wind=wind)
    start = one.initial_context(theta0, phi0)
    lcm = DrakeLcm(lcm_url)
    if log is not None:
        log.attach(lcm)
    refs = one.references.Eval(one.references.get_system().GetMyContextFromRoot(start))
    holding = holding_torques_3d(crane, refs[0], refs[3])
    crane_sim = build_crane3d_plant_sim(crane, motion, lcm, holding, operator, mru, wind,
                                        sensor_period, silent, panel)  # fmt: skip
    sim_p = Simulator(crane_sim.diagram)
    ctx_p = sim_p.get_mutable_context()
    crane_sim.plant.GetMyMutableContextFromRoot(ctx_p).SetContinuousState(
        one.plant.GetMyContextFromRoot(start).get_continuous_state_vector().CopyToVector()
    )
    start_mru(ctx_p, crane_sim.mru, motion)
    # the controller was running: until the first message it has the crane's sensors at t = 0
    ctrl = build_crane3d_controller(crane, swing, lcm, command_period, safety,
                                    crane_sim.sensors(ctx_p))  # fmt: skip
    sim_c = Simulator(ctrl.diagram)
    ctx_c = sim_c.get_mutable_context()
    for axis, index in (("slew", 0), ("luff", 3)):
        # on the law, the PID's integral (the holding torque) copied: no feed-forward
        guard = ctrl.supervisors[axis]
        guard.GetMyMutableContextFromRoot(ctx_c).SetDiscreteState(running_state(refs[index]))
        mine, theirs = ctrl.drives[axis], one.drives[axis]
        for part in ("pid", "limiter"):
            a, b = getattr(mine, part), getattr(theirs, part)
            if a is not None and b is not None:
                a.GetMyMutableContextFromRoot(ctx_c).SetContinuousState(
                    b.GetMyContextFromRoot(start).get_continuous_state_vector().CopyToVector()
                )
    for plane, delay in ctrl.delays.items():
        fill_delay_line(ctx_c, delay, theta0 if plane == "luff" else phi0)
    rates = run_together({"controller": sim_c, "crane": sim_p}, horizon, realtime_rate,
                         {"controller": ctrl.config(), "crane": one.default_config()})  # fmt: skip
    data = {k: lg.FindLog(ctx_p) for k, lg in crane_sim.logs.items()}
    status = {axis: lg.FindLog(ctx_c) for axis, lg in ctrl.status_logs.items()}
    return HilResult(
        t=data["cable"].sample_times(), theta=data["cable"].data()[0],
        beta=data["boom"].data()[0],
        latency=sent_latency(data["received"].data(),
                             data["command"].data()[COMMANDS_3D.fields.index("sensor_time")]),
        ticks=np.array(ctrl.clock.ticks), rate_achieved=rates,
        status_t=status["luff"].sample_times(), status=status["luff"].data(),
        phi=data["cable_out_of_plane"].data()[0], sigma=data["slew"].data()[0],
        slew_status=status["slew"].data(),
        torques={axis: data[f"{axis}_torque"].data()[0] for axis in ("slew", "luff")},
    )  # fmt: skip
