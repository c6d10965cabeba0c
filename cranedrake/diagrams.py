"""The diagram builders, one per scenario family, and their simulation helpers:

* ``build_crane_diagram``: the planar crane on a ship (Figs 5.x cross-checks, 6.3, 6.5, 6.7);
* ``build_platform_diagram``: the ship-motion platform (Fig 4.9);
* ``build_scale_experiment``: the scale crane on the platform with its sensors (Figs 6.4, 6.6).

The crane diagram:

    ship ──roll, heave──► boom tip kinematics / boom-cargo plant ──cable──► DiscreteTimeDelay(tau)
                                    ▲                                             │
                                    │                                  delayed_cable
                       boom angle (FIXED, IDEAL) / torque (PID)                   ▼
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
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np
from pydrake.systems.analysis import ResetIntegratorFromFlags, Simulator
from pydrake.systems.framework import Context, Diagram, DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, LogVectorOutput, MatrixGain

from .params import Crane, DelayedFeedback, ShipMotion
from .systems import (BoomCargoPlant, BoomTipKinematics, CargoPendulum, DelayedFeedbackLaw,
                      ShipMotionSource, holding_torque, make_boom_pid, make_cable_delay)


class BoomDrive(enum.Enum):
    FIXED = "fixed"
    IDEAL = "ideal"
    PID = "pid"


@dataclass
class CraneDiagram:
    """Handles to a built crane diagram. Loggers record every ``log_period`` seconds."""

    diagram: Diagram
    crane: Crane
    motion: ShipMotion
    feedback: DelayedFeedback | None
    drive: BoomDrive
    ship: ShipMotionSource
    plant: object  # CargoPendulum or BoomCargoPlant
    law: object | None
    delay: object | None
    pid: object | None
    boom_reference: object  # output port: [beta, beta', beta''] the boom is told to follow
    cable_log: object
    boom_log: object
    roll_log: object
    heave_log: object
    tip_log: object
    torque_log: object | None

    def initial_context(self, theta0: float = 0.0, theta_dot0: float = 0.0) -> Context:
        """A context with the cable at (theta0, theta_dot0) and the boom at its reference.

        The delay line is filled with the constant history theta(t) = theta0, theta' =
        theta'' = 0 for t < 0 (the cargo was held at theta0 long enough for the controller to
        settle to it, then released at t = 0), and the boom starts where the law (or, without
        a law, the nominal angle beta_0) puts it. With the PID drive the boom also starts at
        its reference rate, and the PID's integrator at the torque that holds the boom still,
        so the run starts without a jump in the reference.
        """
        context = self.diagram.CreateDefaultContext()
        if self.feedback is not None and self.delay is None:  # open loop: fix the input
            self.diagram.get_input_port().FixValue(context, [theta0, 0.0, 0.0])
        if self.delay is not None:
            _fill_delay_line(context, self.delay, self.feedback, theta0)
        if self.drive is BoomDrive.PID:
            _start_boom_on_reference(context, self.plant, self.boom_reference, self.pid,
                                     self.crane, self.crane.pid.ki, theta0, theta_dot0)
        else:
            self.plant.set_cable_state(self.plant.GetMyMutableContextFromRoot(context), theta0,
                                       theta_dot0)
        return context

    def simulate(self, horizon: float, theta0: float = 0.0, theta_dot0: float = 0.0,
                 accuracy: float = 1e-7, integrator: str = "runge_kutta3",
                 progress=None) -> "CraneRun":
        """Simulate from ``initial_context(theta0, theta_dot0)`` for ``horizon`` seconds.

        ``integrator`` is a Drake integrator scheme name (error-controlled at ``accuracy``,
        steps at most T/20). The delay line's samples bound the step in a controlled run.
        ``progress(t, horizon)``, if given, is called as the run advances.
        """
        if not (np.isfinite(horizon) and horizon > 0):
            raise ValueError(f"horizon must be a finite time > 0 s; got {horizon!r}")
        context = self.initial_context(theta0, theta_dot0)
        simulator = Simulator(self.diagram, context)
        scheme = ResetIntegratorFromFlags(simulator, integrator, self.crane.cargo.period / 20)
        scheme.set_target_accuracy(accuracy)
        simulator.Initialize()
        advance(simulator, horizon, progress)
        return CraneRun.from_logs(self, simulator.get_context(), horizon,
                                  scheme.get_num_steps_taken())


def _fill_delay_line(context, delay, feedback, theta0):
    """The constant history theta = theta0, theta' = theta'' = 0 in a DiscreteTimeDelay,
    which holds N + 1 samples."""
    delay.GetMyMutableContextFromRoot(context).SetDiscreteState(
        0, np.tile([theta0, 0.0, 0.0], feedback.delay_steps + 1))


def _start_boom_on_reference(context, plant, reference, pid, crane, ki, theta0,
                             theta_dot0=0.0, torque_per_unit=1.0):
    """Put the coupled plant's boom at its reference angle and rate, the cable at (theta0,
    theta_dot0), and the PID's integrator at the command that holds the boom still
    (``holding_torque`` / ``torque_per_unit``, e.g. N m per volt of a servo). Returns beta."""
    beta, beta_dot = reference.Eval(reference.get_system().GetMyContextFromRoot(context))[0:2]
    plant.set_state(plant.GetMyMutableContextFromRoot(context), beta, theta0, beta_dot,
                    theta_dot0)
    if ki > 0:
        command = holding_torque(beta, theta0, crane) / torque_per_unit
        pid.GetMyMutableContextFromRoot(context).SetContinuousState([command / ki])
    return beta


def _add_boom_reference(builder, crane, feedback, roll_port, x0=None, close_loop=True):
    """The boom's reference [beta, beta', beta'']: the delayed-feedback law behind its delay
    line (whose input the caller connects to the cable signal), or, without a law, the
    constant nominal angle. Returns (law, delay, reference port)."""
    if feedback is None:
        hold = builder.AddNamedSystem("boom_reference", ConstantVectorSource(
            np.array([crane.boom.luff_angle, 0.0, 0.0])))
        return None, None, hold.get_output_port()
    law = builder.AddNamedSystem("delayed_feedback_law", DelayedFeedbackLaw(crane, feedback, x0))
    delay = None
    if close_loop:
        delay = builder.AddNamedSystem("cable_delay", make_cable_delay(feedback))
        builder.Connect(delay.get_output_port(), law.delayed_cable_input)
    else:
        builder.ExportInput(law.delayed_cable_input, "delayed_cable")
    builder.Connect(roll_port, law.roll_input)
    return law, delay, law.boom_reference_output


def _add_boom_pid(builder, gains, reference, estimated_state):
    """Drake's PidController on [beta, beta'] of the reference against ``estimated_state``."""
    pid = builder.AddNamedSystem("boom_pid", make_boom_pid(gains))
    select = builder.AddNamedSystem("reference_angle_and_rate", MatrixGain(np.eye(2, 3)))
    builder.Connect(reference, select.get_input_port())
    builder.Connect(select.get_output_port(), pid.get_input_port_desired_state())
    builder.Connect(estimated_state, pid.get_input_port_estimated_state())
    return pid


def _set_platform_home(diagram, context, reference, motors, home_leg_angle, reduction):
    """The platform at rest at home: the leg reference's history, the motors' state, and
    (when present) the motor encoders' readings and the gearheads' backlash state."""
    home = np.full(3, home_leg_angle)
    reference.set_initial_position(reference.GetMyMutableContextFromRoot(context), home)
    motors.GetMyMutableContextFromRoot(context).SetContinuousState(
        np.concatenate([reduction * home, np.zeros(3)]))
    for system in diagram.GetSystems():
        if system.get_name() == "motor_encoders":
            q = [system.quantize(reduction * a) for a in home]
            system.GetMyMutableContextFromRoot(context).SetDiscreteState(np.concatenate([q, q]))
        elif system.get_name() == "gearhead_backlash":
            system.GetMyMutableContextFromRoot(context).SetDiscreteState(home)


def _collect_logs(logs: dict, context) -> dict:
    """{"t": sample times, name: data} of loggers that share one publish period."""
    out = {}
    for name, logger in logs.items():
        log = logger.FindLog(context)
        out["t"] = log.sample_times().copy()
        out[name] = log.data().copy()
    return out


def advance(simulator: Simulator, horizon: float, progress=None, chunks: int = 50) -> None:
    """``simulator.AdvanceTo(horizon)``, in ``chunks`` steps calling ``progress(t, horizon)``
    after each when a callback is given. Stops early if a monitor ended the run."""
    if progress is None:
        simulator.AdvanceTo(horizon)
        return
    start = simulator.get_context().get_time()
    for i in range(1, chunks + 1):
        status = simulator.AdvanceTo(start + (horizon - start) * i / chunks)
        progress(simulator.get_context().get_time(), horizon)
        if status.reason() == status.ReturnReason.kReachedTerminationCondition:
            break


@dataclass
class CraneRun:
    """Time histories of one simulation (SI units, radians)."""

    horizon: float
    t: np.ndarray
    theta: np.ndarray  # cable angle [rad]
    theta_dot: np.ndarray
    beta: np.ndarray  # boom angle relative to the deck [rad]
    beta_dot: np.ndarray
    roll: np.ndarray
    heave: np.ndarray
    tip: np.ndarray  # (6, n): x, y, x', y', x'', y''
    torque: np.ndarray | None
    steps: int = 0  # integrator steps taken

    @classmethod
    def from_logs(cls, handles: CraneDiagram, context: Context, horizon: float,
                  steps: int = 0) -> "CraneRun":
        def log(logger):
            return logger.FindLog(context)

        cable = log(handles.cable_log)
        t = cable.sample_times()
        return cls(horizon=horizon, t=t, theta=cable.data()[0].copy(),
                   theta_dot=cable.data()[1].copy(),
                   beta=log(handles.boom_log).data()[0].copy(),
                   beta_dot=log(handles.boom_log).data()[1].copy(),
                   roll=log(handles.roll_log).data()[0].copy(),
                   heave=log(handles.heave_log).data()[0].copy(),
                   tip=log(handles.tip_log).data().copy(),
                   torque=(log(handles.torque_log).data()[0].copy()
                           if handles.torque_log is not None else None),
                   steps=steps)

    def as_arrays(self) -> dict:
        out = {"t": self.t, "theta": self.theta, "theta_dot": self.theta_dot, "beta": self.beta,
               "beta_dot": self.beta_dot, "roll": self.roll, "heave": self.heave,
               "tip_x": self.tip[0], "tip_y": self.tip[1]}
        if self.torque is not None:
            out["torque"] = self.torque
        return out


def build_crane_diagram(crane: Crane, motion: ShipMotion, feedback: DelayedFeedback | None = None,
                        drive: BoomDrive = BoomDrive.PID, log_period: float | None = None,
                        x0: float | None = None, close_loop: bool = True) -> CraneDiagram:
    """Wire ship motion, boom, cargo and (optionally) the delayed-feedback controller.

    ``feedback=None`` is the uncontrolled crane; then ``drive`` may be FIXED (rigid boom) or
    PID (boom held at beta_0 by its servo). With a law, ``drive`` is IDEAL or PID. ``x0`` is
    the tip's inertial reference (default: the nominal tip position). ``log_period`` defaults
    to the delay's sample period, or T/200 uncontrolled.

    ``close_loop=False`` (with a law) leaves the delay line out: the diagram is then purely
    continuous, with the law's input exported as ``delayed_cable`` and the plant's cable
    signal as ``cable``, ready for ``Linearize`` (``cranedrake.linearization``).
    """
    drive = BoomDrive(drive)
    if not close_loop and feedback is None:
        raise ValueError("close_loop=False needs a feedback law: it opens the loop at the delay")
    if feedback is not None and drive is BoomDrive.FIXED:
        raise ValueError("drive must be BoomDrive.IDEAL or BoomDrive.PID when a feedback law is "
                         "given; BoomDrive.FIXED is the uncontrolled crane")
    if log_period is None:
        log_period = (feedback.sample_period if feedback is not None
                      else crane.cargo.period / 200.0)
    if not (np.isfinite(log_period) and log_period > 0):
        raise ValueError(f"log_period must be > 0 s; got {log_period!r}")

    builder = DiagramBuilder()
    ship = builder.AddNamedSystem("ship_motion", ShipMotionSource(motion))

    pid = torque_log = None
    law, delay, reference = _add_boom_reference(builder, crane, feedback, ship.roll_output, x0,
                                                close_loop)

    if drive is BoomDrive.PID:
        plant = builder.AddNamedSystem("boom_cargo_plant", BoomCargoPlant(crane))
        builder.Connect(ship.roll_output, plant.roll_input)
        builder.Connect(ship.heave_output, plant.heave_input)
        builder.Connect(ship.sway_output, plant.sway_input)
        pid = _add_boom_pid(builder, crane.pid, reference, plant.boom_state_output)
        builder.Connect(pid.get_output_port_control(), plant.torque_input)
        tip_port = plant.tip_output
        boom_port = plant.boom_state_output
        torque_log = LogVectorOutput(pid.get_output_port_control(), builder, log_period)
    else:
        tip = builder.AddNamedSystem("boom_tip", BoomTipKinematics(crane.boom))
        plant = builder.AddNamedSystem("cargo_pendulum", CargoPendulum(crane.cargo))
        builder.Connect(ship.roll_output, tip.roll_input)
        builder.Connect(ship.heave_output, tip.heave_input)
        builder.Connect(ship.sway_output, tip.sway_input)
        builder.Connect(reference, tip.boom_input)
        builder.Connect(tip.tip_output, plant.tip_input)
        tip_port = tip.tip_output
        boom_port = reference

    if delay is not None:
        builder.Connect(plant.cable_output, delay.get_input_port())
    elif feedback is not None:
        builder.ExportOutput(plant.cable_output, "cable")

    handles = dict(
        cable_log=LogVectorOutput(plant.cable_output, builder, log_period),
        boom_log=LogVectorOutput(boom_port, builder, log_period),
        roll_log=LogVectorOutput(ship.roll_output, builder, log_period),
        heave_log=LogVectorOutput(ship.heave_output, builder, log_period),
        tip_log=LogVectorOutput(tip_port, builder, log_period),
    )
    for name, logger in handles.items():
        logger.set_name(name)
    diagram = builder.Build()
    diagram.set_name("crane")
    return CraneDiagram(diagram=diagram, crane=crane, motion=motion, feedback=feedback,
                        drive=drive, ship=ship, plant=plant, law=law, delay=delay, pid=pid,
                        boom_reference=reference, torque_log=torque_log, **handles)


# ---------------------------------------------------------------------------------------
# The ship-motion platform (chapters 3-4, Fig 4.9)
# ---------------------------------------------------------------------------------------

@dataclass
class PlatformDiagram:
    """Handles to the platform diagram (see ``build_platform_diagram``)."""

    diagram: Diagram
    wrist: object
    drive: object
    reduction: float
    home_leg_angle: float
    reference: object  # StateInterpolatorWithDiscreteDerivative of the leg angles
    motors: object
    logs: dict

    def simulate(self, horizon: float, accuracy: float = 1e-6) -> dict:
        """Run from the home pose; returns the logged arrays (``t`` and one per log)."""
        if not (np.isfinite(horizon) and horizon > 0):
            raise ValueError(f"horizon must be a finite time > 0 s; got {horizon!r}")
        context = self.diagram.CreateDefaultContext()
        _set_platform_home(self.diagram, context, self.reference, self.motors,
                           self.home_leg_angle, self.reduction)
        simulator = Simulator(self.diagram, context)
        simulator.get_mutable_integrator().set_target_accuracy(accuracy)
        simulator.AdvanceTo(horizon)
        return _collect_logs(self.logs, simulator.get_context())


def build_platform_diagram(motion: ShipMotion, wrist=None, drive=None, cg_offset=(0.0, 0.0),
                           control_period: float = 1e-3,
                           log_period: float = 0.01) -> PlatformDiagram:
    """Ship motion -> Euler-rate integrator -> platform pose -> wrist IK -> three PD ->
    amplifier -> motor -> gearhead loops -> forward kinematics of the actual leg angles.

        body rates (p, q, 0) = (roll rate, pitch rate, 0) of ``motion``  (eq 3.9)
        Euler angles, R (eq 3.8, 3.2) -> plunge, deck normal (eqs 3.36-3.41) -> leg angles
        desired leg [angle, rate]: Drake's StateInterpolatorWithDiscreteDerivative at
            ``control_period`` (the thesis's software differentiated sampled positions too)
        motor reference = reduction x leg reference; PD (eq 4.6) on the motor angle; K_a;
        motors (eq 4.16, L = 0); leg angle = motor angle / reduction (100:1, 1:1 four-bar).

    ``cg_offset`` places the simulated centre of gravity horizontally in the initial
    midplane. Logs: ``euler_angles``, ``desired_legs``, ``actual_legs``, ``desired_normal``,
    ``desired_plunge``, ``achieved_normal``, ``achieved_plunge``, ``parasitic``, ``voltage``.
    """
    from .params import PLATFORM_DRIVE, PLATFORM_WRIST

    wrist = PLATFORM_WRIST if wrist is None else wrist
    drive = PLATFORM_DRIVE if drive is None else drive
    if not (np.isfinite(log_period) and log_period > 0):
        raise ValueError(f"log_period must be > 0 s; got {log_period!r}")
    builder = DiagramBuilder()
    p = _add_platform(builder, motion, wrist, drive, cg_offset, control_period)
    euler, ik, pose, fk, pd = p["euler"], p["ik"], p["pose"], p["fk"], p["pd"]
    ports = {"euler_angles": euler.euler_angles_output, "desired_legs": ik.leg_angles_output,
             "actual_legs": p["legs"], "desired_normal": pose.deck_normal_output,
             "desired_plunge": pose.plunge_output, "achieved_normal": fk.deck_normal_output,
             "achieved_plunge": fk.plunge_output, "parasitic": pose.parasitic_output,
             "voltage": pd.get_output_port_control()}
    logs = {name: LogVectorOutput(port, builder, log_period) for name, port in ports.items()}
    diagram = builder.Build()
    diagram.set_name("platform")
    return PlatformDiagram(diagram=diagram, wrist=wrist, drive=drive, reduction=drive.reduction,
                           home_leg_angle=p["home"], reference=p["reference"],
                           motors=p["motors"], logs=logs)


def _add_platform(builder, motion, wrist, drive, cg_offset, control_period) -> dict:
    """Add the platform chain to ``builder``; returns its systems by role."""
    from pydrake.systems.primitives import (Multiplexer,
                                            StateInterpolatorWithDiscreteDerivative)

    from .carpal_wrist import home_leg_angle
    from .systems import (EulerRateIntegrator, PlatformPose, WristForwardKinematics,
                          WristInverseKinematics, make_amplifier, make_leg_pd, make_motors)

    if not (np.isfinite(control_period) and control_period > 0):
        raise ValueError(f"control_period must be > 0 s; got {control_period!r}")
    ship = builder.AddNamedSystem("ship_motion", ShipMotionSource(motion))
    mux = builder.AddNamedSystem("roll_and_pitch", Multiplexer([3, 3]))
    builder.Connect(ship.roll_output, mux.get_input_port(0))
    builder.Connect(ship.pitch_output, mux.get_input_port(1))
    pick = np.zeros((3, 6))
    pick[0, 1] = pick[1, 4] = 1.0  # p = roll rate, q = pitch rate, r = 0
    rates = builder.AddNamedSystem("body_rates", MatrixGain(pick))
    builder.Connect(mux.get_output_port(), rates.get_input_port())
    euler = builder.AddNamedSystem("euler_rate_integrator", EulerRateIntegrator())
    builder.Connect(rates.get_output_port(), euler.body_rates_input)
    pose = builder.AddNamedSystem("platform_pose", PlatformPose(wrist, cg_offset))
    builder.Connect(ship.heave_output, pose.heave_input)
    builder.Connect(euler.rotation_output, pose.rotation_input)
    ik = builder.AddNamedSystem("wrist_ik", WristInverseKinematics(wrist))
    builder.Connect(pose.deck_normal_output, ik.deck_normal_input)
    builder.Connect(pose.plunge_output, ik.plunge_input)
    reference = builder.AddNamedSystem(
        "leg_reference", StateInterpolatorWithDiscreteDerivative(3, control_period, True))
    builder.Connect(ik.leg_angles_output, reference.get_input_port())
    to_motor = builder.AddNamedSystem("motor_reference",
                                      MatrixGain(drive.reduction * np.eye(6)))
    builder.Connect(reference.get_output_port(), to_motor.get_input_port())
    pd = builder.AddNamedSystem("leg_pd", make_leg_pd(drive))
    amp = builder.AddNamedSystem("amplifiers", make_amplifier(drive))
    motors = builder.AddNamedSystem("motors", make_motors(drive.motor))
    builder.Connect(to_motor.get_output_port(), pd.get_input_port_desired_state())
    if drive.encoder_resolution is None:
        builder.Connect(motors.get_output_port(), pd.get_input_port_estimated_state())
    else:  # the PD sees quantized motor angles and their differenced rates
        from .systems.sensors import Encoder

        angles = builder.AddNamedSystem("motor_angles", MatrixGain(np.eye(3, 6)))
        builder.Connect(motors.get_output_port(), angles.get_input_port())
        encoders = builder.AddNamedSystem("motor_encoders", Encoder(
            drive.encoder_resolution, control_period, 3))
        builder.Connect(angles.get_output_port(), encoders.angle_input)
        measured = builder.AddNamedSystem("measured_motor_state", MatrixGain(np.eye(6, 9)))
        builder.Connect(encoders.measured_output, measured.get_input_port())
        builder.Connect(measured.get_output_port(), pd.get_input_port_estimated_state())
    builder.Connect(pd.get_output_port_control(), amp.get_input_port())
    builder.Connect(amp.get_output_port(), motors.get_input_port())
    gear = builder.AddNamedSystem(
        "gearheads", MatrixGain(np.hstack([np.eye(3) / drive.reduction, np.zeros((3, 3))])))
    builder.Connect(motors.get_output_port(), gear.get_input_port())
    legs = gear.get_output_port()
    if drive.backlash > 0:
        from .systems.sensors import Backlash

        lash = builder.AddNamedSystem("gearhead_backlash",
                                      Backlash(drive.backlash, control_period, 3))
        builder.Connect(legs, lash.u_input)
        legs = lash.y_output
    fk = builder.AddNamedSystem("wrist_fk", WristForwardKinematics(wrist))
    builder.Connect(legs, fk.leg_angles_input)
    return dict(ship=ship, euler=euler, pose=pose, ik=ik, reference=reference, pd=pd,
                amplifiers=amp, motors=motors, legs=legs, fk=fk, home=home_leg_angle(wrist))


# ---------------------------------------------------------------------------------------
# The scale-model experiment: the crane on the platform, with its sensors (Figs 6.4, 6.6)
# ---------------------------------------------------------------------------------------

@dataclass
class ExperimentRun:
    """A scale-model run: arrays and, if the cargo came within ``clearance`` of the boom, the
    time it would have struck (the run stops there)."""

    t: np.ndarray
    theta: np.ndarray
    beta: np.ndarray
    roll: np.ndarray
    horizon: float
    strike_time: float | None
    arrays: dict


@dataclass
class ExperimentDiagram:
    diagram: Diagram
    crane: Crane
    feedback: DelayedFeedback | None
    sensors: object
    servo: object
    plant: object
    pid: object
    delay: object | None
    reference: object  # the platform's leg-reference interpolator
    motors: object
    home_leg_angle: float
    reduction: float
    boom_reference: object
    logs: dict
    clearance: float
    pid_gains: object  # the boom PID's gains in volts

    def initial_context(self, theta0: float = 0.0) -> Context:
        """Platform at home, the boom at its reference angle and rate, the delay line filled
        with theta0, the PID's integrator at the command that holds the boom."""
        context = self.diagram.CreateDefaultContext()
        _set_platform_home(self.diagram, context, self.reference, self.motors,
                           self.home_leg_angle, self.reduction)
        if self.delay is not None:
            _fill_delay_line(context, self.delay, self.feedback, theta0)
        beta0 = _start_boom_on_reference(context, self.plant, self.boom_reference, self.pid,
                                         self.crane, self.pid_gains.ki, theta0,
                                         torque_per_unit=self.servo.torque_per_volt)
        for system in self.diagram.GetSystems():  # sampled sensors start on the true values
            if system.get_name() == "boom_encoder":
                q = system.quantize(beta0)
                system.GetMyMutableContextFromRoot(context).SetDiscreteState([q, q])
            elif system.get_name() == "cable_encoder":
                q = system.quantize(theta0 - beta0)
                system.GetMyMutableContextFromRoot(context).SetDiscreteState([q, q])
        return context

    def simulate(self, horizon: float, theta0: float = 0.0, accuracy: float = 1e-6,
                 stop_on_strike: bool = True, integrator: str = "runge_kutta3",
                 max_step: float = 1e-3, progress=None) -> ExperimentRun:
        """Run; stops cleanly (and says when) if the cargo would strike the boom.

        ``integrator`` is a Drake scheme name; with a fixed-step scheme (``runge_kutta2``)
        ``max_step`` is the step and ``accuracy`` is unused."""
        from pydrake.systems.framework import EventStatus

        if not (np.isfinite(horizon) and horizon > 0):
            raise ValueError(f"horizon must be a finite time > 0 s; got {horizon!r}")
        context = self.initial_context(theta0)
        simulator = Simulator(self.diagram, context)
        scheme = ResetIntegratorFromFlags(simulator, integrator, max_step)
        if integrator not in ("runge_kutta2", "semi_explicit_euler"):  # fixed-step schemes
            scheme.set_target_accuracy(accuracy)
        strike = {"t": None}
        length = self.crane.cargo.cable_length

        def monitor(root_context):
            plant_ctx = self.plant.GetMyContextFromRoot(root_context)
            beta, theta = plant_ctx.get_continuous_state_vector().CopyToVector()[0:2]
            gamma = self.plant.roll_input.Eval(plant_ctx)[0] + beta
            # The cargo's distance to the boom's line through the tip, l |cos(theta - gamma)|,
            # bounds its distance to the boom from below: past the clearance, nothing to do.
            if length * abs(np.cos(theta - gamma)) >= self.clearance:
                return EventStatus.Succeeded()
            gap = boom_clearance(self.plant, plant_ctx)
            if gap < self.clearance:
                strike["t"] = root_context.get_time()
                return EventStatus.ReachedTermination(
                    self.diagram, f"cargo within {gap:.3f} m of the boom at "
                                  f"t = {strike['t']:.2f} s")
            return EventStatus.Succeeded()

        if stop_on_strike:
            simulator.set_monitor(monitor)
        advance(simulator, horizon, progress)
        arrays = _collect_logs(self.logs, simulator.get_context())
        return ExperimentRun(t=arrays["t"], theta=arrays["cable"][0], beta=arrays["boom"][0],
                             roll=arrays["deck_roll"][0], horizon=horizon,
                             strike_time=strike["t"], arrays=arrays)


def boom_clearance(plant, plant_context) -> float:
    """Distance [m] from the cargo's centre to the boom's centre line (pivot to tip)."""
    from .kinematics import pivot_motion

    b = plant.crane.boom
    roll = plant.roll_input.Eval(plant_context)
    heave = plant.heave_input.Eval(plant_context)
    sway = plant.sway_input.Eval(plant_context)
    pivot = np.array(pivot_motion(roll, heave, b.pivot_distance, b.pivot_angle, sway)[0:2])
    tip = plant.tip_output.Eval(plant_context)[0:2]
    cargo = plant.cargo_position_output.Eval(plant_context)
    seg = tip - pivot
    s = np.clip((cargo - pivot) @ seg / (seg @ seg), 0.0, 1.0)
    return float(np.linalg.norm(cargo - (pivot + s * seg)))


def build_scale_experiment(crane: Crane, motion: ShipMotion,
                           feedback: DelayedFeedback | None = None, sensors=None, servo=None,
                           clearance: float = 0.076, log_period: float = 0.005,
                           platform_period: float = 1e-3) -> ExperimentDiagram:
    """The 1/24 scale crane on the ship-motion platform, with the experiment's sensors.

    Platform (as ``build_platform_diagram``, simulated CG on the wrist axis in the initial
    midplane) -> its achieved deck motion from the forward kinematics of the motors' leg
    angles (``PlatformDeckMotion``) -> the boom-cargo plant. Boom drive: PID on the measured
    boom angle, in volts, -> servo (``BoomServo``) -> less the motor's friction -> luff
    torque. The
    law (if any) gets the delayed *measured* cable angle and the *measured* roll.

    Sensors (``params.Sensors``; each None/0 is ideal): the tilt sensor samples the deck's
    roll; the boom-pivot encoder quantizes beta; the boom-tip encoder quantizes the cable's
    angle relative to the boom, theta - alpha - beta, from which the computer rebuilds theta
    with the measured alpha and beta. Encoders are read, and their rates differenced, every
    ``sensors.control_period``. The boom motor's Coulomb friction (``BoomMotorFriction``)
    acts between the servo and the boom.

    ``clearance``: the cargo strikes the boom when its centre comes this close to the boom's
    centre line (default 2 in of cargo half-height + 1 in of boom half-width).
    """
    from pydrake.systems.primitives import Adder, Gain, Multiplexer

    from .params import PLATFORM_DRIVE, PLATFORM_WRIST, SCALE_SERVO, PidGains, Sensors
    from .systems.platform_deck import LegStates, PlatformDeckMotion
    from .systems.sensors import BoomMotorFriction, Encoder, SampledTiltSensor

    sensors = Sensors() if sensors is None else sensors
    servo = SCALE_SERVO if servo is None else servo
    wrist, drive = PLATFORM_WRIST, PLATFORM_DRIVE
    if feedback is not None and abs(feedback.sample_period - sensors.control_period) > 1e-12:
        raise ValueError(f"the feedback's sample_period ({feedback.sample_period} s) must equal "
                         f"sensors.control_period ({sensors.control_period} s)")
    builder = DiagramBuilder()
    platform = _add_platform(builder, motion, wrist, drive, (0.0, 0.0), platform_period)
    legs = builder.AddNamedSystem("leg_states", LegStates(drive.motor, drive.reduction))
    builder.Connect(platform["motors"].get_output_port(), legs.motor_state_input)
    builder.Connect(platform["amplifiers"].get_output_port(), legs.voltage_input)
    deck = builder.AddNamedSystem("deck_motion",
                                  PlatformDeckMotion(wrist, crane.boom, platform_period))
    builder.Connect(legs.legs_output, deck.legs_input)

    plant = builder.AddNamedSystem("boom_cargo_plant", BoomCargoPlant(crane))
    builder.Connect(deck.roll_output, plant.roll_input)
    builder.Connect(deck.heave_output, plant.heave_input)
    builder.Connect(deck.sway_output, plant.sway_input)

    # Measured roll.
    if sensors.tilt_sample_rate is None:
        roll_meas = deck.roll_output
    else:
        tilt = builder.AddNamedSystem("tilt_sensor",
                                      SampledTiltSensor(1.0 / sensors.tilt_sample_rate))
        builder.Connect(deck.roll_output, tilt.roll_input)
        roll_meas = tilt.measured_roll_output
    # Measured boom angle [beta, beta', 0].
    pad = builder.AddNamedSystem("boom_state_padded", MatrixGain(np.eye(3, 2)))
    builder.Connect(plant.boom_state_output, pad.get_input_port())
    if sensors.encoder_resolution is None:
        boom_meas = pad.get_output_port()
        cable_meas = plant.cable_output
    else:
        pick_beta = builder.AddNamedSystem("beta", MatrixGain(np.array([[1.0, 0.0]])))
        builder.Connect(plant.boom_state_output, pick_beta.get_input_port())
        boom_enc = builder.AddNamedSystem("boom_encoder", Encoder(sensors.encoder_resolution,
                                                                  sensors.control_period))
        builder.Connect(pick_beta.get_output_port(), boom_enc.angle_input)
        boom_meas = boom_enc.measured_output
        # The tip encoder: theta relative to the boom, theta - alpha - beta.
        mux = builder.AddNamedSystem("cable_roll_boom", Multiplexer([3, 3, 3]))
        builder.Connect(plant.cable_output, mux.get_input_port(0))
        builder.Connect(deck.roll_output, mux.get_input_port(1))
        builder.Connect(pad.get_output_port(), mux.get_input_port(2))
        rel = np.zeros((1, 9))
        rel[0, 0], rel[0, 3], rel[0, 6] = 1.0, -1.0, -1.0
        relative = builder.AddNamedSystem("cable_relative_to_boom", MatrixGain(rel))
        builder.Connect(mux.get_output_port(), relative.get_input_port())
        tip_enc = builder.AddNamedSystem("cable_encoder", Encoder(sensors.encoder_resolution,
                                                                  sensors.control_period))
        builder.Connect(relative.get_output_port(), tip_enc.angle_input)
        rebuild = builder.AddNamedSystem("cable_rebuilt", Adder(3, 3))
        builder.Connect(tip_enc.measured_output, rebuild.get_input_port(0))
        builder.Connect(roll_meas, rebuild.get_input_port(1))
        builder.Connect(boom_meas, rebuild.get_input_port(2))
        cable_meas = rebuild.get_output_port()

    # Boom reference and PID (in volts).
    law, delay, reference = _add_boom_reference(builder, crane, feedback, roll_meas)
    if delay is not None:
        builder.Connect(cable_meas, delay.get_input_port())
    g = servo.torque_per_volt
    volts = PidGains(crane.pid.kp / g, crane.pid.ki / g, crane.pid.kd / g)
    measured2 = builder.AddNamedSystem("measured_angle_and_rate", MatrixGain(np.eye(2, 3)))
    builder.Connect(boom_meas, measured2.get_input_port())
    pid = _add_boom_pid(builder, volts, reference, measured2.get_output_port())
    motor = builder.AddNamedSystem("boom_servo", Gain(g, 1))
    builder.Connect(pid.get_output_port_control(), motor.get_input_port())
    friction = builder.AddNamedSystem("boom_motor_friction", BoomMotorFriction(sensors.friction))
    builder.Connect(motor.get_output_port(), friction.drive_torque_input)
    rate = builder.AddNamedSystem("beta_rate", MatrixGain(np.array([[0.0, 1.0]])))
    builder.Connect(plant.boom_state_output, rate.get_input_port())
    builder.Connect(rate.get_output_port(), friction.boom_rate_input)
    builder.Connect(friction.boom_torque_output, plant.torque_input)

    ports = {"cable": plant.cable_output, "boom": plant.boom_state_output,
             "deck_roll": deck.roll_output, "deck_heave": deck.heave_output,
             "deck_sway": deck.sway_output, "measured_cable": cable_meas,
             "measured_roll": roll_meas, "command": pid.get_output_port_control(),
             "cargo": plant.cargo_position_output}
    logs = {name: LogVectorOutput(port, builder, log_period) for name, port in ports.items()}
    diagram = builder.Build()
    diagram.set_name("scale_experiment")
    return ExperimentDiagram(
        diagram=diagram, crane=crane, feedback=feedback, sensors=sensors, servo=servo,
        plant=plant, pid=pid, delay=delay, reference=platform["reference"],
        motors=platform["motors"], home_leg_angle=platform["home"], reduction=drive.reduction,
        boom_reference=reference, logs=logs, clearance=clearance, pid_gains=volts)
