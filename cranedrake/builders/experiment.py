"""The 1/24 scale crane on the ship-motion platform, with the experiment's sensors (Figs 6.4,
6.6, the sensor study).

    platform (AddPlatform) -> achieved deck motion (forward kinematics of the motors' legs)
        -> boom-cargo plant -> sensors (tilt, encoders) -> delay line -> law -> PID (volts)
        -> servo -> less the motor's friction -> luff torque
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.common import RandomDistribution, RandomGenerator
from pydrake.systems.analysis import SimulatorConfig
from pydrake.systems.framework import Context, Diagram, DiagramBuilder
from pydrake.systems.primitives import (
    Adder,
    ConstantVectorSource,
    FirstOrderLowPassFilter,
    Gain,
    MatrixGain,
    Multiplexer,
    RandomSource,
    Saturation,
    ZeroOrderHold,
)

from cranedrake.builders.parts import (
    BOOM_STATE,
    CABLE,
    TIP,
    AddBoomCargoPlant,
    AddBoomPid,
    AddBoomReference,
    AddCableDelay,
    AddLoggers,
    PlanarStrikeGeometry,
    StrikeMonitor,
    fill_delay_line,
    motion_channel,
    simulate_crane,
    simulator_config,
    start_boom_on_reference,
)
from cranedrake.builders.platform import AddPlatform, Platform
from cranedrake.files.record import Channel, RunRecord
from cranedrake.params import (
    PLATFORM_DRIVE,
    PLATFORM_WRIST,
    SCALE_SERVO,
    Boom,
    BoomServo,
    Crane,
    DelayedFeedback,
    PidGains,
    Sensors,
)
from cranedrake.systems import (
    BoomHoldingTorque,
    BoomMotorFriction,
    ComputedTorqueDrive,
    Encoder,
    LegStates,
    PlatformDeckMotion,
    SampledTiltSensor,
    StickSlipFriction,
    holding_torque,
)

#: The boom rates taken as stuck by the stick-slip friction [rad/s] (ASSUMPTION: well below
#: the controlled boom's rates, ~1e-2 rad/s, above the integrator's round-off).
STICK_BAND = 1e-4
#: Fixed-step RK2 at the platform's 1 ms control period: the sampled sensors and the platform
#: loop bound the step anyway (``tests/test_experiment.py`` compares it with RK3).
EXPERIMENT_CONFIG = simulator_config("runge_kutta2", 1e-3, None)
#: The cargo strikes the boom when its centre comes this close to the boom's centre line [m]:
#: 2 in of cargo half-height + 1 in of boom half-width.
CLEARANCE = 0.076


@dataclass
class ExperimentDiagram:
    """Handles to the scale experiment (``build_scale_experiment``)."""

    diagram: Diagram
    crane: Crane
    feedback: DelayedFeedback | None
    sensors: Sensors
    servo: BoomServo
    platform: Platform
    deck: object  # PlatformDeckMotion: the deck's roll, heave and sway
    plant: object
    pid: object | None  # the boom PID (None with the computed-torque drive)
    pid_gains: PidGains  # the boom PID's gains in volts
    delay: object | None
    boom_reference: object
    boom_encoder: object | None
    cable_encoder: object | None
    loggers: dict
    clearance: float
    finest_period: float  # the shortest sampling period: platform, computer, tilt, loggers
    command_hold: object | None = None  # ZeroOrderHold of the PID's command (volts)
    servo_lag: object | None = None  # the servo's FirstOrderLowPassFilter (torque)

    def initial_context(self, theta0: float = 0.0) -> Context:
        """Platform at home, the boom at its reference angle and rate, the delay line filled
        with theta0, the PID's integrator at the command that holds the boom, the sampled
        encoders on the true values."""
        context = self.diagram.CreateDefaultContext()
        if self.sensors.tilt_noise is not None:  # the seeded noise (only random element)
            self.diagram.SetRandomContext(context, RandomGenerator(self.sensors.noise_seed))
        self.platform.set_home(context)
        if self.delay is not None:
            fill_delay_line(context, self.delay, self.feedback, theta0)
        ki = self.pid_gains.ki if self.pid is not None else 0.0  # computed torque: no integral
        beta0 = start_boom_on_reference(
            context,
            self.plant,
            self.boom_reference,
            self.pid,
            self.crane,
            ki,
            theta0,
            torque_per_unit=self.servo.torque_per_volt,
        )
        # The held command and the servo's lag start at the torque that holds the boom.
        torque = float(holding_torque(beta0, theta0, self.crane))
        if self.command_hold is not None:
            self.command_hold.GetMyMutableContextFromRoot(context).SetDiscreteState(
                [torque / self.servo.torque_per_volt]
            )
        if self.servo_lag is not None:
            self.servo_lag.set_initial_output_value(
                self.servo_lag.GetMyMutableContextFromRoot(context), [torque]
            )
        for encoder, angle in ((self.boom_encoder, beta0), (self.cable_encoder, theta0 - beta0)):
            if encoder is not None:
                q = encoder.quantize(angle)
                encoder.GetMyMutableContextFromRoot(context).SetDiscreteState([q, q])
        return context

    def simulate(
        self,
        horizon: float,
        theta0: float = 0.0,
        config: SimulatorConfig = EXPERIMENT_CONFIG,
        progress=None,
    ) -> RunRecord:
        """Run under Drake's ``config`` (default ``EXPERIMENT_CONFIG``); stops cleanly, and
        records when (``strike_time``), if the cargo comes within ``clearance`` of the boom or
        crosses its line (``StrikeMonitor``; a start already there is refused).
        ``events["min_boom_clearance_m"]``: the cargo's closest approach to the boom."""
        p = self.plant
        geometry = PlanarStrikeGeometry(
            self.crane, self.deck, p, p.boom_state_output, p.tip_output, p.cargo_position_output
        )
        monitor = StrikeMonitor(self.crane, geometry, p, self.clearance)
        return simulate_crane(
            self.diagram,
            self.initial_context(theta0),
            horizon,
            config,
            self.loggers,
            monitor,
            self.finest_period,
            progress,
        )


def make_tilt_noise(sensors: Sensors) -> RandomSource:
    """The tilt sensor's noise source: unit Gaussian samples, one a reading (every tilt
    sample, or every loop for an unsampled sensor), seeded through the diagram's
    ``SetRandomContext`` (``ExperimentDiagram.initial_context``)."""
    period = 1.0 / sensors.tilt_sample_rate if sensors.tilt_sample_rate else sensors.control_period
    return RandomSource(RandomDistribution.kGaussian, 1, period)


def AddPlatformDeck(
    builder: DiagramBuilder, motion, boom: Boom, platform_period: float = 1e-3
) -> tuple:
    """The ship-motion platform (``AddPlatform``: the thesis's wrist and drive, the simulated
    CG on the wrist's axis in the initial midplane) playing ``motion``, and the deck motion a
    crane with ``boom`` sees on it (``PlatformDeckMotion``, from the forward kinematics of
    the motors' leg angles, every ``platform_period``). Nothing on the deck acts back on the
    platform. Returns ``(platform, deck)``."""
    wrist, drive = PLATFORM_WRIST, PLATFORM_DRIVE
    platform = AddPlatform(builder, motion, wrist, drive, (0.0, 0.0), platform_period)
    legs = builder.AddNamedSystem("leg_states", LegStates(drive.motor, drive.reduction))
    builder.Connect(platform.motors.get_output_port(), legs.motor_state_input)
    builder.Connect(platform.amplifiers.get_output_port(), legs.voltage_input)
    deck = builder.AddNamedSystem("deck_motion", PlatformDeckMotion(wrist, boom, platform_period))
    builder.Connect(legs.legs_output, deck.legs_input)
    return platform, deck


def AddTiltSensor(builder, sensors: Sensors, roll):
    """The platform's tilt sensor on the deck's roll port ``roll``: its first-order lag
    (``sensors.tilt_lag``), its seeded noise (``sensors.tilt_noise``) and its sampling
    (``sensors.tilt_sample_rate``), each left out where None. Returns the measured roll's
    port [alpha, alpha', alpha'']."""
    roll_seen = roll
    if sensors.tilt_lag is not None:
        lag = builder.AddNamedSystem("tilt_lag", FirstOrderLowPassFilter(sensors.tilt_lag, 3))
        builder.Connect(roll_seen, lag.get_input_port())
        roll_seen = lag.get_output_port()
    if sensors.tilt_noise is not None:
        noise = builder.AddNamedSystem("tilt_noise", make_tilt_noise(sensors))
        scaled = builder.AddNamedSystem(
            "tilt_noise_level", MatrixGain(np.array([[sensors.tilt_noise], [0.0], [0.0]]))
        )
        noisy = builder.AddNamedSystem("tilt_with_noise", Adder(2, 3))
        builder.Connect(noise.get_output_port(), scaled.get_input_port())
        builder.Connect(roll_seen, noisy.get_input_port(0))
        builder.Connect(scaled.get_output_port(), noisy.get_input_port(1))
        roll_seen = noisy.get_output_port()
    if sensors.tilt_sample_rate is None:
        return roll_seen
    tilt = builder.AddNamedSystem("tilt_sensor", SampledTiltSensor(1.0 / sensors.tilt_sample_rate))
    builder.Connect(roll_seen, tilt.roll_input)
    return tilt.measured_roll_output


@dataclass
class ExperimentEncoders:
    """The measured boom angle [beta, beta', 0] and cable angle (``AddExperimentEncoders``),
    and the two encoders (None on ideal sensors)."""

    boom: object
    cable: object
    boom_encoder: object = None
    cable_encoder: object = None


def AddExperimentEncoders(builder, sensors: Sensors, plant, deck, roll_meas) -> ExperimentEncoders:
    """The boom-pivot encoder (quantizes beta) and the boom-tip encoder (quantizes the cable's
    angle relative to the boom, theta - alpha - beta, from which the computer rebuilds theta
    with the measured roll ``roll_meas`` and boom angle), read every
    ``sensors.control_period``; exact where ``sensors.encoder_resolution`` is None."""
    pad = builder.AddNamedSystem("boom_state_padded", MatrixGain(np.eye(3, 2)))
    builder.Connect(plant.boom_state_output, pad.get_input_port())
    if sensors.encoder_resolution is None:
        return ExperimentEncoders(pad.get_output_port(), plant.cable_output)
    pick_beta = builder.AddNamedSystem("beta", MatrixGain(np.array([[1.0, 0.0]])))
    builder.Connect(plant.boom_state_output, pick_beta.get_input_port())
    boom_enc = builder.AddNamedSystem(
        "boom_encoder", Encoder(sensors.encoder_resolution, sensors.control_period)
    )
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
    tip_enc = builder.AddNamedSystem(
        "cable_encoder", Encoder(sensors.encoder_resolution, sensors.control_period)
    )
    builder.Connect(relative.get_output_port(), tip_enc.angle_input)
    rebuild = builder.AddNamedSystem("cable_rebuilt", Adder(3, 3))
    builder.Connect(tip_enc.measured_output, rebuild.get_input_port(0))
    builder.Connect(roll_meas, rebuild.get_input_port(1))
    builder.Connect(boom_meas, rebuild.get_input_port(2))
    return ExperimentEncoders(boom_meas, rebuild.get_output_port(), boom_enc, tip_enc)


def AddComputedTorqueCommand(
    builder,
    crane: Crane,
    servo: BoomServo,
    sensors: Sensors,
    reference,
    boom_measured,
    cable_measured,
    roll_meas,
    plant,
):
    """Eq 5.15 (``ComputedTorqueDrive``) on what the experiment's computer measures (no heave
    or sway sensor: zeros), in volts. Returns (the drive, its command port [V])."""
    ct = builder.AddNamedSystem("computed_torque_drive", ComputedTorqueDrive(crane))
    if sensors.encoder_resolution is None:  # exact: the state (no loop through theta'')
        cable2_port = plant.cable_state_output
    else:
        cable2 = builder.AddNamedSystem("measured_cable_angle_and_rate", MatrixGain(np.eye(2, 3)))
        builder.Connect(cable_measured, cable2.get_input_port())
        cable2_port = cable2.get_output_port()
    unmeasured = builder.AddNamedSystem(
        "unmeasured_heave_and_sway", ConstantVectorSource(np.zeros(3))
    )
    builder.Connect(reference, ct.reference_input)
    builder.Connect(boom_measured, ct.boom_state_input)
    builder.Connect(cable2_port, ct.cable_state_input)
    builder.Connect(roll_meas, ct.roll_input)
    builder.Connect(unmeasured.get_output_port(), ct.heave_input)
    builder.Connect(unmeasured.get_output_port(), ct.sway_input)
    to_volts = builder.AddNamedSystem("torque_to_volts", Gain(1.0 / servo.torque_per_volt, 1))
    builder.Connect(ct.torque_output, to_volts.get_input_port())
    return ct, to_volts.get_output_port()


def AddBoomServo(builder, sensors: Sensors, servo: BoomServo, command):
    """The computer's held command (``sensors.command_hold``: a ``ZeroOrderHold`` once a loop)
    -> the servo's gain, torque lag and torque range (``BoomServo``). Returns (the drive torque's
    port, the hold, the lag), either of the last two None where absent."""
    hold = lag = None
    if sensors.command_hold:  # the computer's analog output, written once a loop
        hold = builder.AddNamedSystem("command_hold", ZeroOrderHold(sensors.control_period, 1))
        builder.Connect(command, hold.get_input_port())
        command = hold.get_output_port()
    motor = builder.AddNamedSystem("boom_servo", Gain(servo.torque_per_volt, 1))
    builder.Connect(command, motor.get_input_port())
    torque_port = motor.get_output_port()
    if servo.time_constant is not None:
        lag = builder.AddNamedSystem("servo_lag", FirstOrderLowPassFilter(servo.time_constant, 1))
        builder.Connect(torque_port, lag.get_input_port())
        torque_port = lag.get_output_port()
    if servo.pull_only or servo.max_torque is not None:
        low, high = servo.torque_range
        clip = builder.AddNamedSystem("servo_torque_range", Saturation([low], [high]))
        builder.Connect(torque_port, clip.get_input_port())
        torque_port = clip.get_output_port()
    return torque_port, hold, lag


def AddBoomMotorFriction(
    builder, crane: Crane, sensors: Sensors, servo: BoomServo, plant, deck, drive_torque
) -> None:
    """The boom motor's friction between the servo's torque ``drive_torque`` and the plant's
    luff torque: smoothed Coulomb (``BoomMotorFriction``), or stick-slip with
    ``sensors.breakaway`` (``StickSlipFriction`` against the holding torque from the plant's own
    dynamics, ``BoomHoldingTorque``)."""
    rate = builder.AddNamedSystem("beta_rate", MatrixGain(np.array([[0.0, 1.0]])))
    builder.Connect(plant.boom_state_output, rate.get_input_port())
    if sensors.breakaway is None:
        friction = builder.AddNamedSystem(
            "boom_motor_friction", BoomMotorFriction(sensors.friction)
        )
        builder.Connect(drive_torque, friction.drive_torque_input)
        builder.Connect(rate.get_output_port(), friction.boom_rate_input)
        builder.Connect(friction.boom_torque_output, plant.torque_input)
        return
    friction = builder.AddNamedSystem(
        "boom_motor_friction",
        StickSlipFriction(sensors.breakaway, sensors.friction, 0.0, STICK_BAND),
    )
    holding = builder.AddNamedSystem(
        "boom_holding_torque", BoomHoldingTorque(crane, servo.reflected_inertia)
    )
    builder.Connect(plant.boom_state_output, holding.boom_state_input)
    builder.Connect(plant.cable_state_output, holding.cable_state_input)
    for name in ("roll", "heave", "sway"):
        builder.Connect(getattr(deck, f"{name}_output"), holding.GetInputPort(name))
    builder.Connect(drive_torque, friction.drive_input)
    builder.Connect(holding.holding_output, friction.holding_input)
    builder.Connect(rate.get_output_port(), friction.rate_input)
    builder.Connect(friction.net_output, plant.torque_input)


def build_scale_experiment(
    crane: Crane,
    motion,
    feedback: DelayedFeedback | None = None,
    sensors: Sensors | None = None,
    servo: BoomServo = SCALE_SERVO,
    clearance: float = CLEARANCE,
    log_period: float = 0.005,
    platform_period: float = 1e-3,
    drive: str = "pid",
) -> ExperimentDiagram:
    """The 1/24 scale crane on the ship-motion platform, with the experiment's sensors.

    Platform (``AddPlatform``, simulated CG on the wrist axis in the initial midplane) -> its
    achieved deck motion from the forward kinematics of the motors' leg angles
    (``PlatformDeckMotion``) -> the boom-cargo plant. Boom drive: PID on the measured boom
    angle, in volts (held once a loop with ``sensors.command_hold``), -> servo (``BoomServo``:
    its gain, its torque lag, its torque range, the cable pulling only; its rotor's inertia is
    added to the boom's) -> plus the motor's friction (smoothed, or stick-slip with
    ``sensors.breakaway``) -> luff torque. The law (if any) gets the delayed *measured* cable
    angle and the *measured* roll.

    Sensors (``params.Sensors``; each None/0 is ideal): the tilt sensor samples the deck's
    roll; the boom-pivot encoder quantizes beta; the boom-tip encoder quantizes the cable's
    angle relative to the boom, theta - alpha - beta, from which the computer rebuilds theta
    with the measured alpha and beta. Encoders are read, and their rates differenced, every
    ``sensors.control_period``. The boom motor's Coulomb friction (``BoomMotorFriction``)
    acts between the servo and the boom.

    ``clearance``: the cargo strikes the boom when its centre comes this close to the boom's
    centre line (default ``CLEARANCE``).

    Logged signals: the cable (theta, ...), the boom (beta, beta_dot), the deck's roll, heave
    and sway with their rates, the measured cable signal and roll, the PID's command [V], the
    tip's motion (the cargo's position follows from it and theta, ``kinematics.cargo_position``).
    """
    sensors = Sensors() if sensors is None else sensors
    if drive not in ("pid", "computed_torque"):
        raise ValueError(f"drive must be pid or computed_torque; got {drive!r}")
    if feedback is not None and abs(feedback.sample_period - sensors.control_period) > 1e-12:
        raise ValueError(
            f"the feedback's sample_period ({feedback.sample_period} s) must equal "
            f"sensors.control_period ({sensors.control_period} s)"
        )
    builder = DiagramBuilder()
    platform, deck = AddPlatformDeck(builder, motion, crane.boom, platform_period)
    plant = AddBoomCargoPlant(builder, crane, deck, servo.reflected_inertia)

    roll_meas = AddTiltSensor(builder, sensors, deck.roll_output)
    enc = AddExperimentEncoders(builder, sensors, plant, deck, roll_meas)
    boom_meas, cable_meas = enc.boom, enc.cable

    # Boom reference and the drive's command (in volts).
    law, reference = AddBoomReference(builder, crane, feedback, roll_meas)
    delay = None if law is None else AddCableDelay(builder, feedback, cable_meas, law)
    volts = servo.in_volts(crane.pid)
    measured2 = builder.AddNamedSystem("measured_angle_and_rate", MatrixGain(np.eye(2, 3)))
    builder.Connect(boom_meas, measured2.get_input_port())
    pid = ct = None
    if drive == "pid":
        pid = AddBoomPid(builder, volts, reference, measured2.get_output_port())
        command_port = pid.get_output_port_control()
    else:
        ct, command_port = AddComputedTorqueCommand(
            builder,
            crane,
            servo,
            sensors,
            reference,
            measured2.get_output_port(),
            cable_meas,
            roll_meas,
            plant,
        )
    torque_port, hold, lag = AddBoomServo(builder, sensors, servo, command_port)
    AddBoomMotorFriction(builder, crane, sensors, servo, plant, deck, torque_port)

    measured = Channel(tuple(f"measured_{n}" for n in CABLE.names), CABLE.units)
    channels = {
        "cable": (plant.cable_output, CABLE),
        "boom": (plant.boom_state_output, BOOM_STATE),
        "roll": (deck.roll_output, motion_channel("roll", "rad")),
        "heave": (deck.heave_output, motion_channel("heave", "m")),
        "sway": (deck.sway_output, motion_channel("sway", "m")),
        "measured_cable": (cable_meas, measured),
        "measured_roll": (roll_meas, motion_channel("measured_roll", "rad")),
        "command": (command_port, Channel(("command",), ("V",))),
        "tip": (plant.tip_output, TIP),
    }
    loggers = AddLoggers(builder, channels, log_period)
    diagram = builder.Build()
    diagram.set_name("scale_experiment")
    return ExperimentDiagram(
        diagram=diagram,
        crane=crane,
        feedback=feedback,
        sensors=sensors,
        servo=servo,
        platform=platform,
        deck=deck,
        plant=plant,
        pid=pid,
        pid_gains=volts,
        delay=delay,
        boom_reference=reference,
        boom_encoder=enc.boom_encoder,
        cable_encoder=enc.cable_encoder,
        loggers=loggers,
        clearance=clearance,
        command_hold=hold,
        servo_lag=lag,
        finest_period=min(
            platform_period,
            sensors.control_period,
            log_period,
            1.0 / sensors.tilt_sample_rate if sensors.tilt_sample_rate else np.inf,
        ),
    )
