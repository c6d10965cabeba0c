"""A log of every message on the crane's bus, and its replay into a ``RunRecord`` (issue 29).

``MessageLog`` subscribes to the channels of the message set (``realtime.messages``) on a
``DrakeLcm`` and keeps, for each message as it arrives, the wall-clock time of its arrival, the
sender's timestamp and its values. ``save`` writes them to one ``.npz`` (atomically:
``files.outputs.save_npz``), with the channels' fields and units, so that a log names what it
holds. ``replay`` reads such a file back as a ``RunRecord`` on the sensors' time base:

* every sensor field as a signal (``theta``, ``beta``, ``roll``, ...);
* the command's fields but its ``sensor_time`` (the planar crane's ``luff_torque`` and
  ``hold``; the 3-D crane's ``slew_torque``, ``luff_torque``, ``slew_hold`` and
  ``luff_hold``): the last command that had arrived when each sensor message did (a drive
  applied its torque while its hold was 0, and held its axis on its brake while it was 1);
* ``manual``: the operator panel's last word when each sensor message arrived (1: the
  operator had the boom);
* ``command_latency``: that command's arrival less the timestamp of the sensor message it was
  computed from, on the wall clock of the process that logged (so only for a log of one process
  or of clocks in step).

A log is of one message set (``realtime.messages.PLANAR`` or ``CRANE3D``); ``replay`` tells
which from the channels it holds. ``cranedrake replay LOG.npz`` writes the record's CSV and a
plot of it.
"""

from __future__ import annotations

import threading
import time
from pathlib import Path

import numpy as np
from drake import lcmt_drake_signal

from cranedrake.files.outputs import save_npz
from cranedrake.files.record import RunRecord
from cranedrake.params import require
from cranedrake.realtime.messages import CRANE3D, PLANAR, Channel, MessageSet

#: The message sets a log can hold.
SETS = (PLANAR, CRANE3D)


def _channels(messages: MessageSet) -> tuple:
    return (messages.sensors, messages.commands, messages.operator)


class MessageLog:
    """Every message of ``messages``' channels (module docstring), once ``attach``ed to a
    bus."""

    def __init__(self, messages: MessageSet = PLANAR):
        require(isinstance(messages, MessageSet), "messages", "a realtime.messages.MessageSet",
                messages)  # fmt: skip
        self.channels = _channels(messages)
        for c in self.channels:
            require(isinstance(c, Channel), "channels", "realtime.messages.Channel", c)
        self.rows = {c.name: [] for c in self.channels}
        self._lock = threading.Lock()

    def attach(self, lcm) -> None:
        """Subscribe to every channel on ``lcm`` (a ``DrakeLcm``); messages are taken when its
        subscriptions are handled (each diagram's ``LcmInterfaceSystem`` does, every step)."""
        for c in self.channels:
            lcm.Subscribe(channel=c.name, handler=self._handler(c))

    def _handler(self, channel: Channel):
        def take(data: bytes):
            m = lcmt_drake_signal.decode(data)
            with self._lock:
                self.rows[channel.name].append(
                    (time.perf_counter(), m.timestamp * 1e-6, *[float(v) for v in m.val])
                )

        return take

    def arrays(self) -> dict:
        """The log as named arrays: per channel ``<name>.wall``, ``<name>.stamp``,
        ``<name>.values`` (messages x fields), ``<name>.fields``, ``<name>.units``."""
        out = {}
        with self._lock:
            rows = {k: list(v) for k, v in self.rows.items()}
        for c in self.channels:
            data = np.array(rows[c.name], dtype=float).reshape(-1, 2 + c.size)
            out[f"{c.name}.wall"] = data[:, 0]
            out[f"{c.name}.stamp"] = data[:, 1]
            out[f"{c.name}.values"] = data[:, 2:]
            out[f"{c.name}.fields"] = np.array(c.fields)
            out[f"{c.name}.units"] = np.array(c.units)
        return out

    def save(self, path) -> Path:
        """Write the log (``arrays``) to ``path`` (.npz), atomically."""
        return save_npz(path, self.arrays())


def replay(path) -> RunRecord:
    """The ``RunRecord`` of a saved log (module docstring)."""
    path = Path(path)
    with np.load(path, allow_pickle=False) as data:
        arrays = {k: data[k] for k in data.files}
    held = [m for m in SETS if f"{m.sensors.name}.values" in arrays]
    require(len(held) == 1, "message log", "a cranedrake message log of one message set ("
            + " or ".join(m.sensors.name for m in SETS) + ")", path.name)  # fmt: skip
    messages = held[0]
    sensors, commands, operator = _channels(messages)
    for c in _channels(messages):
        for key in ("wall", "stamp", "values", "fields"):
            require(f"{c.name}.{key}" in arrays, "message log", f"a cranedrake message log with "
                    f"{c.name}", path.name)  # fmt: skip
        fields = tuple(str(f) for f in arrays[f"{c.name}.fields"])
        require(fields == c.fields, f"{c.name} fields", f"{c.fields}", fields)
    s = sensors.name
    stamp, wall, values = arrays[f"{s}.stamp"], arrays[f"{s}.wall"], arrays[f"{s}.values"]
    require(stamp.size >= 2, "message log", "at least two sensor messages", stamp.size)
    order = np.argsort(stamp, kind="stable")
    stamp, wall, values = stamp[order], wall[order], values[order]
    keep = np.r_[True, np.diff(stamp) > 0]  # one sample per sensor timestamp
    stamp, wall, values = stamp[keep], wall[keep], values[keep]
    signals = {name: values[:, i] for i, name in enumerate(sensors.fields)}
    units = dict(zip(sensors.fields, sensors.units, strict=True))
    c = commands.name
    c_wall, c_values = arrays[f"{c}.wall"], arrays[f"{c}.values"]
    stamp_at = commands.fields.index("sensor_time")
    last = {name: np.full(stamp.size, np.nan) for name in commands.fields}
    latency = np.full(stamp.size, np.nan)
    if c_wall.size:
        at = np.searchsorted(c_wall, wall, side="right") - 1  # the last command arrived
        has = at >= 0
        for i, name in enumerate(commands.fields):
            last[name][has] = c_values[at[has], i]
        # the command's arrival less its sensor message's arrival (one wall clock)
        sensor_wall = np.interp(c_values[at[has], stamp_at], stamp, wall)
        latency[has] = c_wall[at[has]] - sensor_wall
    for name, unit in zip(commands.fields, commands.units, strict=True):
        if name != "sensor_time":
            signals[name], units[name] = last[name], unit
    signals["command_latency"], units["command_latency"] = latency, "s"
    o_wall, o_values = arrays[f"{operator.name}.wall"], arrays[f"{operator.name}.values"]
    manual = np.zeros(stamp.size)  # no panel message yet: the law
    if o_wall.size:
        at = np.searchsorted(o_wall, wall, side="right") - 1
        manual[at >= 0] = o_values[at[at >= 0], 0]
    signals["manual"], units["manual"] = manual, "1"
    t = stamp - stamp[0]
    return RunRecord(t=t, signals=signals, units=units, horizon=float(t[-1]))
