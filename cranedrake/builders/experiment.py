"""The 1/24 scale crane on the ship-motion platform, with the experiment's sensors (Figs 6.4,
6.6, the sensor study).

    platform (AddPlatform) -> achieved deck motion (forward kinematics of the motors' legs)
        -> boom-cargo plant -> sensors (tilt, encoders) -> delay line -> law -> PID (volts)
        -> servo -> less the motor's friction -> luff torque
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.common import RandomGenerator
from pydrake.systems.analysis import SimulatorConfig
from pydrake.systems.framework import Context, Diagram, DiagramBuilder
from pydrake.systems.primitives import (
    MatrixGain,
)

from cranedrake.builders.experiment_parts import (
    AddBoomMotorFriction,
    AddBoomServo,
    AddCableObserver,
    AddComputedTorqueCommand,
    AddExperimentEncoders,
    AddTiltSensor,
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
    fill_delay_line,
    motion_channel,
    simulate_crane,
    simulator_config,
    start_boom_on_reference,
)
from cranedrake.builders.platform import AddPlatform, Platform
from cranedrake.builders.strike import PlanarStrikeGeometry, StrikeMonitor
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
from cranedrake.params.observer import CableObserver
from cranedrake.systems import (
    LegStates,
    PlatformDeckMotion,
    holding_torque,
)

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
    observer: object | None = None  # the CableAngleObserver (None: the raw rebuild)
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
            fill_delay_line(context, self.delay, theta0)
        ki = self.pid_gains.ki if self.pid is not None else 0.0  # computed torque: no integral
        # With an observer the law's start reads its estimate, which reads the encoders, which
        # read the boom's start: from a guess at the nominal luff angle, a second pass starts
        # the boom on the consistent reference (``lanes.experiment_inputs`` starts the same).
        beta0 = self.crane.boom.luff_angle
        for _ in range(1 if self.observer is None else 2):
            if self.observer is not None:
                self._set_readings(context, theta0, beta0)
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
        self._set_readings(context, theta0, beta0)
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
        return context

    def _set_readings(self, context, theta0: float, beta0: float) -> None:
        """The encoders on the true angles of a start at (theta0, beta0), the observer's
        estimate there."""
        for encoder, angle in ((self.boom_encoder, beta0), (self.cable_encoder, theta0 - beta0)):
            if encoder is not None:
                q = encoder.quantize(angle)
                encoder.GetMyMutableContextFromRoot(context).SetDiscreteState([q, q])
        if self.observer is not None:
            self.observer.set_initial(
                self.observer.GetMyMutableContextFromRoot(context), theta0, beta0
            )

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
    observer: CableObserver | None = None,
) -> ExperimentDiagram:
    """The 1/24 scale crane on the ship-motion platform, with the experiment's sensors.

    Platform (``AddPlatform``, simulated CG on the wrist axis in the initial midplane) -> its
    achieved deck motion from the forward kinematics of the motors' leg angles
    (``PlatformDeckMotion``) -> the boom-cargo plant. Boom drive: PID on the measured boom
    angle, in volts (held once a loop with ``sensors.command_hold``), -> servo (``BoomServo``:
    its gain, its torque lag, its torque range, the cable pulling only; its rotor's inertia is
    added to the boom's) -> plus the motor's friction (smoothed, or stick-slip with
    ``sensors.breakaway``) -> luff torque. The law (if any) gets the delayed *measured* cable
    angle and the *measured* roll; with an ``observer`` (``params.CableObserver``), their
    estimates by the cable-angle observer (``systems.CableAngleObserver``: a Kalman filter on
    the encoders and the tilt sensor).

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
    # The Python LeafSystems (compiled=False): the experiment's lane is checked against this
    # diagram bit for bit, and its quantizers would turn a last-digit difference into a step.
    plant = AddBoomCargoPlant(builder, crane, deck, servo.reflected_inertia, compiled=False)

    roll_meas, readings = AddTiltSensor(builder, sensors, deck.roll_output)
    enc = AddExperimentEncoders(builder, sensors, plant, deck, roll_meas)
    boom_meas, cable_meas = enc.boom, enc.cable
    cable_observer = None
    if observer is not None:  # the law reads the observer's estimates instead
        if feedback is None:
            raise ValueError("an observer feeds the delayed-feedback law: give feedback too")
        cable_observer = AddCableObserver(
            builder, crane, observer, sensors, enc, roll_meas, readings
        )
        cable_meas, roll_meas = cable_observer.cable_output, cable_observer.roll_output

    # Boom reference and the drive's command (in volts).
    law, reference = AddBoomReference(builder, crane, feedback, roll_meas, compiled=False)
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
        observer=cable_observer,
        finest_period=min(
            platform_period,
            sensors.control_period,
            log_period,
            1.0 / sensors.tilt_sample_rate if sensors.tilt_sample_rate else np.inf,
        ),
    )
