"""The crane's message set (issue 29): the channels between a crane (or its simulated
stand-in, ``realtime.crane_loop.build_crane_plant_sim``) and the controller
(``build_crane_controller``), as Drake's ``lcmt_drake_signal`` (a named vector and a
timestamp in microseconds), and the systems that turn a channel into a vector and back.

A channel (``Channel``) has a name, its fields in order with their units, its period and its
sender. A crane's PLC or a sensor bridge implements the interface by publishing
``SENSORS`` at its period and applying ``COMMANDS``:

* ``CRANEDRAKE_CRANE_SENSORS``, from the crane every 5 ms: theta [rad], theta_dot [rad/s],
  theta_ddot [rad/s^2] (the cable angle from the tip encoders, and its rates); beta [rad],
  beta_dot [rad/s] (the boom's luff encoder); roll [rad], roll_rate [rad/s],
  roll_acceleration [rad/s^2], sway [m], sway_rate [m/s], sway_acceleration [m/s^2] (the
  motion reference unit); luff_drive_torque [N m] (the torque the luff drive applies, as
  it reports it: the commanded one, or its brake's while it holds).
* ``CRANEDRAKE_CRANE_OPERATOR``, from the operator's panel when the operator acts: manual
  [1 or 0] (1: the operator takes the boom, 0: the law has it) and beta_operator [rad] (the
  luff angle the operator asks for); the controller blends between them without a step
  (``realtime.supervisor``).
* ``CRANEDRAKE_CRANE_COMMANDS``, from the controller every control period: luff_torque
  [N m] (the luff drive's command); sensor_time [s] (the timestamp of the sensor message it
  was computed from: the crane measures the loop's latency from it); hold [1 or 0] (1: the
  controller is not driving the boom (waiting, in its safe hold or refused,
  ``realtime.supervisor``), so the drive holds the boom where it is on its own brake and
  encoder, and luff_torque is to be ignored).

The 3-D crane (``realtime.crane3d_loop``) has its own set (``CRANE3D``), on channels
``CRANEDRAKE_CRANE3D_*``: its sensors every 5 ms are the planar crane's cable angle with
the out-of-plane angle phi and its rates, the slew encoder sigma [rad], sigma_dot [rad/s],
the luff encoder, the hoist's paid-out length l [m], l_dot, l_ddot (the law acts on the
current pendulum), and the motion reference unit's six motions surge, sway, heave [m], roll,
pitch, yaw [rad], each with ``_rate`` and ``_acceleration``, and each drive's applied torque,
slew_drive_torque and luff_drive_torque [N m]; its commands are slew_torque and
luff_torque [N m], sensor_time [s], and a hold flag per drive (slew_hold, luff_hold); its
operator's panel is manual, sigma_operator and beta_operator [rad].

The same tables are in docs/realtime.md.

ASSUMPTION: the rates are the sensor bridge's (the tip encoders' angle differentiated, the
motion reference unit's rates and accelerations): the law (eq 5.14) takes the delayed cable
angle and the ship's roll and sway each with their first two derivatives, and gives the
boom's reference with its rates.

The timestamp is the sender's time in microseconds (simulation time for the simulated crane,
which runs at real-time rate). A message whose fields are not the channel's is refused by
name (``MessageDecoder``): a bridge that sends the wrong vector is a configuration error, not
a signal.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from drake import lcmt_drake_signal
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import BasicVector, LeafSystem
from pydrake.systems.lcm import LcmSubscriberSystem

from cranedrake.params import require
from cranedrake.systems.crane3d_plant import SHIP_PORTS, SHIP_UNITS


@dataclass(frozen=True)
class Channel:
    """A channel of the message set (module docstring): its LCM ``name``, ``fields`` and
    their ``units`` (in order), the ``period`` [s] its sender publishes at (None: the
    controller's sample period), and the ``sender``."""

    name: str
    fields: tuple
    units: tuple
    period: float | None
    sender: str

    def __post_init__(self):
        require(len(self.fields) == len(self.units) >= 1, "fields", "one unit per field",
                (self.fields, self.units))  # fmt: skip

    @property
    def size(self) -> int:
        return len(self.fields)


#: The crane's sensors (module docstring).
SENSORS = Channel(
    "CRANEDRAKE_CRANE_SENSORS",
    (
        "theta",
        "theta_dot",
        "theta_ddot",
        "beta",
        "beta_dot",
        "roll",
        "roll_rate",
        "roll_acceleration",
        "sway",
        "sway_rate",
        "sway_acceleration",
        "luff_drive_torque",
    ),
    (
        "rad",
        "rad/s",
        "rad/s^2",
        "rad",
        "rad/s",
        "rad",
        "rad/s",
        "rad/s^2",
        "m",
        "m/s",
        "m/s^2",
        "N m",
    ),  # fmt: skip
    0.005,
    "crane",
)
#: The controller's commands (module docstring).
COMMANDS = Channel(
    "CRANEDRAKE_CRANE_COMMANDS",
    ("luff_torque", "sensor_time", "hold"),
    ("N m", "s", "1"),
    None,
    "controller",
)


#: The operator's panel: take the boom by hand (manual 1, to the luff angle beta_operator)
#: or give it to the law (manual 0); sent when the operator acts (the controller keeps the
#: last one; none yet: the law).
OPERATOR = Channel(
    "CRANEDRAKE_CRANE_OPERATOR", ("manual", "beta_operator"), ("1", "rad"), None, "operator"
)


#: The 3-D crane's sensors (module docstring): the cable's in-plane angle theta and
#: out-of-plane angle phi (the tip encoders), each with its two rates; the slew encoder
#: (sigma, sigma_dot) and the luff encoder (beta, beta_dot); the hoist's paid-out length l
#: with its two rates (the winch's encoder); the motion reference unit's six motions with
#: their rates and accelerations.
SENSORS_3D = Channel(
    "CRANEDRAKE_CRANE3D_SENSORS",
    ("theta", "theta_dot", "theta_ddot", "phi", "phi_dot", "phi_ddot", "sigma", "sigma_dot",
     "beta", "beta_dot", "l", "l_dot", "l_ddot")
    + tuple(f"{n}{s}" for n in SHIP_PORTS for s in ("", "_rate", "_acceleration"))
    + ("slew_drive_torque", "luff_drive_torque"),
    ("rad", "rad/s", "rad/s^2") * 2 + ("rad", "rad/s") * 2 + ("m", "m/s", "m/s^2")
    + tuple(f"{SHIP_UNITS[n]}{s}" for n in SHIP_PORTS for s in ("", "/s", "/s^2"))
    + ("N m", "N m"),
    0.005,
    "crane",
)  # fmt: skip
#: The 3-D crane's commands: each drive's torque and its own hold flag (as ``COMMANDS``'
#: ``hold``: the drive holds its axis on its brake and ignores the torque), and the sensor
#: message's timestamp.
COMMANDS_3D = Channel(
    "CRANEDRAKE_CRANE3D_COMMANDS",
    ("slew_torque", "luff_torque", "sensor_time", "slew_hold", "luff_hold"),
    ("N m", "N m", "s", "1", "1"),
    None,
    "controller",
)
#: The 3-D crane's operator panel: manual 1 takes both drives, to sigma_operator and
#: beta_operator (as ``OPERATOR``).
OPERATOR_3D = Channel(
    "CRANEDRAKE_CRANE3D_OPERATOR",
    ("manual", "sigma_operator", "beta_operator"),
    ("1", "rad", "rad"),
    None,
    "operator",
)


#: Each drive's encoder field.
ENCODERS = {"luff": "beta", "slew": "sigma"}


@dataclass(frozen=True)
class MessageSet:
    """A crane's three channels (sensors, commands, operator) and, per drive, the fields
    that are its command (``torque``, ``hold``), its encoder (``encoder``: angle, rate) and
    its operator angle (``operator``): the planar crane's luff drive, the 3-D crane's slew
    and luff drives."""

    sensors: Channel
    commands: Channel
    operator: Channel

    def torque(self, axis: str) -> int:
        """The index of the axis's torque in the commands."""
        return self.commands.fields.index(f"{axis}_torque")

    def hold(self, axis: str) -> int:
        """The index of the axis's hold flag in the commands."""
        name = f"{axis}_hold" if f"{axis}_hold" in self.commands.fields else "hold"
        return self.commands.fields.index(name)

    def drive_torque(self, axis: str) -> int:
        """The index of the torque the axis's drive reports in the sensors."""
        return self.sensors.fields.index(f"{axis}_drive_torque")

    def encoder(self, axis: str) -> int:
        """The index of the axis's angle in the sensors (its rate follows it)."""
        return self.sensors.fields.index(ENCODERS[axis])

    def operator_angle(self, axis: str) -> int:
        """The index of the axis's angle in the operator's panel."""
        return self.operator.fields.index(f"{ENCODERS[axis]}_operator")


#: The planar crane's message set (its luff drive).
PLANAR = MessageSet(SENSORS, COMMANDS, OPERATOR)
#: The 3-D crane's message set (its slew and luff drives).
CRANE3D = MessageSet(SENSORS_3D, COMMANDS_3D, OPERATOR_3D)


class MessageEncoder(LeafSystem):
    """A vector of ``channel``'s fields into an ``lcmt_drake_signal`` (its ``coord`` the
    field names, its ``timestamp`` the context's time in microseconds). Doubles only: a
    message's boundary is not in a linearised loop."""

    def __init__(self, channel: Channel):
        super().__init__()
        self.channel = channel
        self.DeclareVectorInputPort("value", channel.size)
        self.DeclareAbstractOutputPort(
            "message", lambda: AbstractValue.Make(lcmt_drake_signal()), self._message
        )

    def _message(self, context, output):
        m = lcmt_drake_signal()
        v = self.get_input_port().Eval(context)
        m.dim = self.channel.size
        m.val = [float(x) for x in v]
        m.coord = list(self.channel.fields)
        m.timestamp = int(round(context.get_time() * 1e6))
        output.set_value(m)


class MessageDecoder(LeafSystem):
    """An ``lcmt_drake_signal`` of ``channel`` into the vector of its fields (``value``) and
    [the message's timestamp [s], whether one has arrived] (``received``); before the first
    message, ``default``. A message with other fields is refused (ValueError) by name.
    Doubles only, as ``MessageEncoder``."""

    def __init__(self, channel: Channel, default):
        super().__init__()
        self.channel = channel
        self.default = np.asarray(default, dtype=float)
        require(self.default.shape == (channel.size,), "default",
                f"{channel.size} values ({', '.join(channel.fields)})", default)  # fmt: skip
        self.DeclareAbstractInputPort("message", AbstractValue.Make(lcmt_drake_signal()))
        self.DeclareVectorOutputPort("value", channel.size, self._value)
        self.DeclareVectorOutputPort("received", 2, self._received)

    def _read(self, context):
        m = self.get_input_port().Eval(context)
        if m.dim == 0:  # nothing yet
            return None
        if m.dim != self.channel.size or tuple(m.coord) != self.channel.fields:
            raise ValueError(
                f"{self.channel.name}: a message with fields {tuple(m.coord)}; the channel's "
                f"are {self.channel.fields} ({', '.join(self.channel.units)})"
            )
        return m

    def _value(self, context, output: BasicVector):
        m = self._read(context)
        output.SetFromVector(self.default if m is None else np.array(m.val))

    def _received(self, context, output: BasicVector):
        m = self._read(context)
        output.SetFromVector([0.0, 0.0] if m is None else [m.timestamp * 1e-6, 1.0])


def AddChannelInput(builder, lcm, channel: Channel, default) -> MessageDecoder:
    """Subscribe to ``channel`` on ``lcm`` and decode it; returns the decoder (its
    ``value`` and ``received`` ports)."""
    sub = builder.AddNamedSystem(
        f"{channel.name}_subscriber",
        LcmSubscriberSystem.Make(channel.name, lcmt_drake_signal, lcm),
    )
    decoder = builder.AddNamedSystem(f"{channel.name}_decoder", MessageDecoder(channel, default))
    builder.Connect(sub.get_output_port(), decoder.get_input_port())
    return decoder


class ChannelPublisher(LeafSystem):
    """Publish the ``lcmt_drake_signal`` on its input as ``channel`` on ``lcm`` every
    ``period`` [s] (as Drake's ``LcmPublisherSystem``), except within the ``silent``
    intervals [(start, end), ...] of simulation time: a sensor bridge that stops sending
    (the watchdog's test, ``realtime.crane_loop.build_crane_plant_sim``)."""

    def __init__(self, channel: Channel, lcm, period: float, silent=()):
        super().__init__()
        require(np.isfinite(period) and period > 0, "period", "> 0 s", period)
        self.silent = tuple((float(a), float(b)) for a, b in silent)
        for a, b in self.silent:
            require(0 <= a < b, "silent interval", "(start, end) with 0 <= start < end s", (a, b))
        self.channel, self.lcm = channel, lcm
        self.DeclareAbstractInputPort("message", AbstractValue.Make(lcmt_drake_signal()))
        self.DeclarePeriodicPublishEvent(period, 0.0, self._publish)

    def _publish(self, context):
        t = context.get_time()
        if any(a <= t < b for a, b in self.silent):
            return
        self.lcm.Publish(self.channel.name, self.get_input_port().Eval(context).encode())


def AddChannelOutput(builder, lcm, channel: Channel, port, period: float, silent=()):
    """Encode ``port`` as ``channel`` and publish it on ``lcm`` every ``period`` [s]
    (``ChannelPublisher``: not within the ``silent`` intervals)."""
    encoder = builder.AddNamedSystem(f"{channel.name}_encoder", MessageEncoder(channel))
    builder.Connect(port, encoder.get_input_port())
    pub = builder.AddNamedSystem(
        f"{channel.name}_publisher", ChannelPublisher(channel, lcm, period, silent)
    )
    builder.Connect(encoder.get_output_port(), pub.get_input_port())
    return pub
