"""The ship-motion platform (chapters 3-4, Fig 4.9):

    ship motion -> body rates (p, q, 0) -> Euler-rate integrator (eq 3.8) -> platform pose
    (eqs 3.36-3.41) -> wrist IK -> three (PD -> amplifier -> motor -> gearhead) loops ->
    forward kinematics of the actual leg angles.

``AddPlatform`` adds the chain to any builder (the scale experiment mounts the crane on it);
``build_platform_diagram`` is the platform alone, with its loggers.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.systems.analysis import SimulatorConfig
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import (
    MatrixGain,
    Multiplexer,
    StateInterpolatorWithDiscreteDerivative,
)

from cranedrake.builders.parts import AddLoggers, AddShipMotion, run_simulation, simulator_config
from cranedrake.files.record import Channel, RunRecord
from cranedrake.params import PLATFORM_DRIVE, PLATFORM_WRIST, CarpalWrist, LegDrive, ShipMotion
from cranedrake.physics.carpal_wrist import home_leg_angle
from cranedrake.systems import (
    Backlash,
    Encoder,
    EulerRateIntegrator,
    PlatformPose,
    WristForwardKinematics,
    WristInverseKinematics,
    make_amplifier,
    make_leg_pd,
    make_motors,
)


@dataclass
class Platform:
    """The platform's systems, by role (``AddPlatform``)."""

    ship: object
    euler: object
    pose: object
    ik: object
    reference: object  # StateInterpolatorWithDiscreteDerivative of the leg angles
    pd: object
    amplifiers: object
    motors: object
    encoders: object | None
    backlash: object | None
    legs: object  # output port: the actual leg angles
    fk: object
    drive: LegDrive
    home_leg_angle: float

    def set_home(self, context) -> None:
        """The platform at rest at home: the leg reference's history, the motors' state, and
        (when present) the motor encoders' readings and the gearheads' backlash state."""
        home = np.full(3, self.home_leg_angle)
        reduction = self.drive.reduction
        self.reference.set_initial_position(
            self.reference.GetMyMutableContextFromRoot(context), home
        )
        self.motors.GetMyMutableContextFromRoot(context).SetContinuousState(
            np.concatenate([reduction * home, np.zeros(3)])
        )
        if self.encoders is not None:
            q = [self.encoders.quantize(reduction * a) for a in home]
            self.encoders.GetMyMutableContextFromRoot(context).SetDiscreteState(
                np.concatenate([q, q])
            )
        if self.backlash is not None:
            self.backlash.GetMyMutableContextFromRoot(context).SetDiscreteState(home)


def AddEulerRateIntegrator(builder: DiagramBuilder, ship) -> EulerRateIntegrator:
    """The Euler-rate integrator (eq 3.8) fed the body rates (p, q, r) = (roll rate, pitch
    rate, 0) of ``ship`` (eq 3.9: the ship source's roll and pitch rates are taken as body
    rates, as the thesis does for the platform)."""
    mux = builder.AddNamedSystem("roll_and_pitch", Multiplexer([3, 3]))
    builder.Connect(ship.roll_output, mux.get_input_port(0))
    builder.Connect(ship.pitch_output, mux.get_input_port(1))
    pick = np.zeros((3, 6))
    pick[0, 1] = pick[1, 4] = 1.0  # p = roll rate, q = pitch rate, r = 0
    rates = builder.AddNamedSystem("body_rates", MatrixGain(pick))
    builder.Connect(mux.get_output_port(), rates.get_input_port())
    euler = builder.AddNamedSystem("euler_rate_integrator", EulerRateIntegrator())
    builder.Connect(rates.get_output_port(), euler.body_rates_input)
    return euler


def simulate_euler_angles(
    motion: ShipMotion,
    horizon: float,
    log_period: float = 0.005,
    config: SimulatorConfig | None = None,
) -> RunRecord:
    """Eq 3.8 integrated for the body rates of ``motion`` (``AddEulerRateIntegrator``), by
    default by error-controlled RK5 at 1e-12: a record with ``euler`` = [phi, theta, psi]."""
    config = simulator_config("runge_kutta5", 0.01, 1e-12) if config is None else config
    builder = DiagramBuilder()
    euler = AddEulerRateIntegrator(builder, AddShipMotion(builder, motion))
    loggers = AddLoggers(
        builder, {"euler": (euler.euler_angles_output, Channel(("euler",), ("rad",)))}, log_period
    )
    diagram = builder.Build()
    simulator = run_simulation(diagram, diagram.CreateDefaultContext(), horizon, config)
    return RunRecord.from_loggers(loggers, simulator.get_context(), horizon)


def AddPlatform(
    builder: DiagramBuilder,
    motion: ShipMotion,
    wrist: CarpalWrist = PLATFORM_WRIST,
    drive: LegDrive = PLATFORM_DRIVE,
    cg_offset=(0.0, 0.0),
    control_period: float = 1e-3,
) -> Platform:
    """Add the platform chain to ``builder``.

        body rates (p, q, 0) = (roll rate, pitch rate, 0) of ``motion``  (eq 3.9)
        Euler angles, R (eq 3.8, 3.2) -> plunge, deck normal (eqs 3.36-3.41) -> leg angles
        desired leg [angle, rate]: Drake's StateInterpolatorWithDiscreteDerivative at
            ``control_period`` (the thesis's software differentiated sampled positions too)
        motor reference = reduction x leg reference; PD (eq 4.6) on the motor angle; K_a;
        motors (eq 4.16, L = 0); leg angle = motor angle / reduction (100:1, 1:1 four-bar).

    With ``drive.encoder_resolution`` the PD sees quantized motor angles and their
    differenced rates; with ``drive.backlash`` a sampled backlash sits after the gearheads.
    ``cg_offset`` places the simulated centre of gravity horizontally in the initial midplane.
    """
    if not (np.isfinite(control_period) and control_period > 0):
        raise ValueError(f"control_period must be > 0 s; got {control_period!r}")
    ship = AddShipMotion(builder, motion)
    euler = AddEulerRateIntegrator(builder, ship)
    pose = builder.AddNamedSystem("platform_pose", PlatformPose(wrist, cg_offset))
    builder.Connect(ship.heave_output, pose.heave_input)
    builder.Connect(euler.rotation_output, pose.rotation_input)
    ik = builder.AddNamedSystem("wrist_ik", WristInverseKinematics(wrist))
    builder.Connect(pose.deck_normal_output, ik.deck_normal_input)
    builder.Connect(pose.plunge_output, ik.plunge_input)
    reference = builder.AddNamedSystem(
        "leg_reference", StateInterpolatorWithDiscreteDerivative(3, control_period, True)
    )
    builder.Connect(ik.leg_angles_output, reference.get_input_port())
    to_motor = builder.AddNamedSystem("motor_reference", MatrixGain(drive.reduction * np.eye(6)))
    builder.Connect(reference.get_output_port(), to_motor.get_input_port())
    pd = builder.AddNamedSystem("leg_pd", make_leg_pd(drive))
    amp = builder.AddNamedSystem("amplifiers", make_amplifier(drive))
    motors = builder.AddNamedSystem("motors", make_motors(drive.motor))
    builder.Connect(to_motor.get_output_port(), pd.get_input_port_desired_state())
    encoders = None
    if drive.encoder_resolution is None:
        builder.Connect(motors.get_output_port(), pd.get_input_port_estimated_state())
    else:  # the PD sees quantized motor angles and their differenced rates
        angles = builder.AddNamedSystem("motor_angles", MatrixGain(np.eye(3, 6)))
        builder.Connect(motors.get_output_port(), angles.get_input_port())
        encoders = builder.AddNamedSystem(
            "motor_encoders", Encoder(drive.encoder_resolution, control_period, 3)
        )
        builder.Connect(angles.get_output_port(), encoders.angle_input)
        measured = builder.AddNamedSystem("measured_motor_state", MatrixGain(np.eye(6, 9)))
        builder.Connect(encoders.measured_output, measured.get_input_port())
        builder.Connect(measured.get_output_port(), pd.get_input_port_estimated_state())
    builder.Connect(pd.get_output_port_control(), amp.get_input_port())
    builder.Connect(amp.get_output_port(), motors.get_input_port())
    gear = builder.AddNamedSystem(
        "gearheads", MatrixGain(np.hstack([np.eye(3) / drive.reduction, np.zeros((3, 3))]))
    )
    builder.Connect(motors.get_output_port(), gear.get_input_port())
    legs = gear.get_output_port()
    lash = None
    if drive.backlash > 0:
        lash = builder.AddNamedSystem(
            "gearhead_backlash", Backlash(drive.backlash, control_period, 3)
        )
        builder.Connect(legs, lash.u_input)
        legs = lash.y_output
    fk = builder.AddNamedSystem("wrist_fk", WristForwardKinematics(wrist))
    builder.Connect(legs, fk.leg_angles_input)
    return Platform(
        ship=ship,
        euler=euler,
        pose=pose,
        ik=ik,
        reference=reference,
        pd=pd,
        amplifiers=amp,
        motors=motors,
        encoders=encoders,
        backlash=lash,
        legs=legs,
        fk=fk,
        drive=drive,
        home_leg_angle=home_leg_angle(wrist),
    )


@dataclass
class PlatformDiagram:
    """Handles to the platform diagram (``build_platform_diagram``)."""

    diagram: Diagram
    wrist: CarpalWrist
    platform: Platform
    loggers: dict
    finest_period: float

    def simulate(self, horizon: float, config: SimulatorConfig | None = None) -> RunRecord:
        """Run from the home pose (default: error-controlled RK3 at 1e-6, steps <= 0.1 s)."""
        config = simulator_config("runge_kutta3", 0.1, 1e-6) if config is None else config
        context = self.diagram.CreateDefaultContext()
        self.platform.set_home(context)
        simulator = run_simulation(
            self.diagram, context, horizon, config, finest_period=self.finest_period
        )
        return RunRecord.from_loggers(
            self.loggers,
            simulator.get_context(),
            horizon,
            steps=simulator.get_integrator().get_num_steps_taken(),
        )


def build_platform_diagram(
    motion: ShipMotion,
    wrist: CarpalWrist = PLATFORM_WRIST,
    drive: LegDrive = PLATFORM_DRIVE,
    cg_offset=(0.0, 0.0),
    control_period: float = 1e-3,
    log_period: float = 0.01,
) -> PlatformDiagram:
    """The platform alone (``AddPlatform``), logging every ``log_period`` seconds the signals
    ``euler_angles`` [psi, theta, phi], ``desired_legs``, ``actual_legs``, ``desired_normal``,
    ``desired_plunge``, ``achieved_normal``, ``achieved_plunge``, ``parasitic`` (surge,
    sway) and ``voltage`` (the amplifiers' inputs)."""
    builder = DiagramBuilder()
    p = AddPlatform(builder, motion, wrist, drive, cg_offset, control_period)

    def vector(name, unit):
        return Channel((name,), (unit,))

    channels = {
        "euler_angles": (p.euler.euler_angles_output, vector("euler_angles", "rad")),
        "desired_legs": (p.ik.leg_angles_output, vector("desired_legs", "rad")),
        "actual_legs": (p.legs, vector("actual_legs", "rad")),
        "desired_normal": (p.pose.deck_normal_output, vector("desired_normal", "1")),
        "desired_plunge": (p.pose.plunge_output, vector("desired_plunge", "m")),
        "achieved_normal": (p.fk.deck_normal_output, vector("achieved_normal", "1")),
        "achieved_plunge": (p.fk.plunge_output, vector("achieved_plunge", "m")),
        "parasitic": (p.pose.parasitic_output, vector("parasitic", "m")),
        "voltage": (p.pd.get_output_port_control(), vector("voltage", "V")),
    }
    loggers = AddLoggers(builder, channels, log_period)
    diagram = builder.Build()
    diagram.set_name("platform")
    return PlatformDiagram(
        diagram=diagram,
        wrist=wrist,
        platform=p,
        loggers=loggers,
        finest_period=min(control_period, log_period),
    )
