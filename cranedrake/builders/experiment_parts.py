"""The scale experiment's parts (``builders.experiment`` wires them): the tilt sensor with its lag,
noise and sampling, the boom and cable encoders, the computed-torque command on the measured
signals, the boom servo (the held command, its gain, torque lag and range) and the boom motor's
friction.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.common import RandomDistribution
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

from cranedrake.params import (
    BoomServo,
    Crane,
    Sensors,
)
from cranedrake.systems import (
    BoomHoldingTorque,
    BoomMotorFriction,
    ComputedTorqueDrive,
    Encoder,
    SampledTiltSensor,
    StickSlipFriction,
)
from cranedrake.systems.cable_observer import CableAngleObserver, experiment_observer

#: The boom rates taken as stuck by the stick-slip friction [rad/s] (ASSUMPTION: well below
#: the controlled boom's rates, ~1e-2 rad/s, above the integrator's round-off).
STICK_BAND = 1e-4


def make_tilt_noise(sensors: Sensors) -> RandomSource:
    """The tilt sensor's noise source: unit Gaussian samples, one a reading (every tilt
    sample, or every loop for an unsampled sensor), seeded through the diagram's
    ``SetRandomContext`` (``ExperimentDiagram.initial_context``)."""
    period = 1.0 / sensors.tilt_sample_rate if sensors.tilt_sample_rate else sensors.control_period
    return RandomSource(RandomDistribution.kGaussian, 1, period)


def AddTiltSensor(builder, sensors: Sensors, roll):
    """The platform's tilt sensor on the deck's roll port ``roll``: its first-order lag
    (``sensors.tilt_lag``), its seeded noise (``sensors.tilt_noise``) and its sampling
    (``sensors.tilt_sample_rate``), each left out where None. Returns the measured roll's
    port [alpha, alpha', alpha''] and the port of its count of readings (None unsampled)."""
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
        return roll_seen, None
    tilt = builder.AddNamedSystem("tilt_sensor", SampledTiltSensor(1.0 / sensors.tilt_sample_rate))
    builder.Connect(roll_seen, tilt.roll_input)
    return tilt.measured_roll_output, tilt.readings_output


@dataclass
class ExperimentEncoders:
    """The measured boom angle [beta, beta', 0] and cable angle (``AddExperimentEncoders``),
    the tip encoder's own reading [theta - alpha - beta, ...] (``relative``), and the two
    encoders (None on ideal sensors)."""

    boom: object
    cable: object
    relative: object
    boom_encoder: object = None
    cable_encoder: object = None


def AddExperimentEncoders(builder, sensors: Sensors, plant, deck, roll_meas) -> ExperimentEncoders:
    """The boom-pivot encoder (quantizes beta) and the boom-tip encoder (quantizes the cable's
    angle relative to the boom, theta - alpha - beta, from which the computer rebuilds theta
    with the measured roll ``roll_meas`` and boom angle), read every
    ``sensors.control_period``; exact where ``sensors.encoder_resolution`` is None."""
    pad = builder.AddNamedSystem("boom_state_padded", MatrixGain(np.eye(3, 2)))
    builder.Connect(plant.boom_state_output, pad.get_input_port())
    # The tip encoder's angle: theta relative to the boom, theta - alpha - beta.
    mux = builder.AddNamedSystem("cable_roll_boom", Multiplexer([3, 3, 3]))
    builder.Connect(plant.cable_output, mux.get_input_port(0))
    builder.Connect(deck.roll_output, mux.get_input_port(1))
    builder.Connect(pad.get_output_port(), mux.get_input_port(2))
    rel = np.zeros((1, 9))
    rel[0, 0], rel[0, 3], rel[0, 6] = 1.0, -1.0, -1.0
    relative = builder.AddNamedSystem("cable_relative_to_boom", MatrixGain(rel))
    builder.Connect(mux.get_output_port(), relative.get_input_port())
    if sensors.encoder_resolution is None:
        exact = builder.AddNamedSystem("cable_relative_padded", MatrixGain(np.eye(3, 1)))
        builder.Connect(relative.get_output_port(), exact.get_input_port())
        return ExperimentEncoders(
            pad.get_output_port(), plant.cable_output, exact.get_output_port()
        )
    pick_beta = builder.AddNamedSystem("beta", MatrixGain(np.array([[1.0, 0.0]])))
    builder.Connect(plant.boom_state_output, pick_beta.get_input_port())
    boom_enc = builder.AddNamedSystem(
        "boom_encoder", Encoder(sensors.encoder_resolution, sensors.control_period)
    )
    builder.Connect(pick_beta.get_output_port(), boom_enc.angle_input)
    boom_meas = boom_enc.measured_output
    tip_enc = builder.AddNamedSystem(
        "cable_encoder", Encoder(sensors.encoder_resolution, sensors.control_period)
    )
    builder.Connect(relative.get_output_port(), tip_enc.angle_input)
    rebuild = builder.AddNamedSystem("cable_rebuilt", Adder(3, 3))
    builder.Connect(tip_enc.measured_output, rebuild.get_input_port(0))
    builder.Connect(roll_meas, rebuild.get_input_port(1))
    builder.Connect(boom_meas, rebuild.get_input_port(2))
    return ExperimentEncoders(
        boom_meas, rebuild.get_output_port(), tip_enc.measured_output, boom_enc, tip_enc
    )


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


def AddCableObserver(builder, crane: Crane, spec, sensors: Sensors, encoders, roll_meas, readings):
    """The cable-angle observer (``systems.CableAngleObserver``, designed for these sensors by
    ``experiment_observer``) on the encoders' readings and the tilt sensor's (``roll_meas``,
    its count of readings ``readings``). Returns the observer; its ``cable`` and ``roll``
    outputs feed the law in place of the raw rebuild and the tilt sensor."""
    design = experiment_observer(crane, spec, sensors)
    observer = builder.AddNamedSystem("cable_observer", CableAngleObserver(design))
    builder.Connect(encoders.boom, observer.boom_input)
    builder.Connect(encoders.relative, observer.cable_input)
    builder.Connect(roll_meas, observer.roll_input)
    if observer.readings_input is not None:
        builder.Connect(readings, observer.readings_input)
    return observer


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
