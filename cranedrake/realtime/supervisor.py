"""The controller's safety layer (issue 29): what stands between the law and the luff drive
when the controller runs on a crane.

``Supervisor`` takes the law's boom reference and gives the boom PID the reference it may
follow, stepped at the controller's period h (``supervise``, one plain function, is the
whole logic):

* **Watchdog.** Each sensor message carries its timestamp. If no new one has arrived for more
  than ``Safety.watchdog_periods`` sensor periods, the controller holds: the law is off, and
  the command's ``hold`` field tells the drive to hold the boom where it is, on its own brake
  and encoder (the controller's measurements have stopped, so its PID cannot). Its own
  reference follows the boom as measured (mode ``HOLD``), so the PID's error stays at zero,
  nothing winds up. When messages come again, the controller waits the law's delay tau (its
  delay line then holds no sample of the silence: a stale sample would reach the law tau
  later as a step), then blends from the held angle back onto the law over ``ramp_s``.
* **Seated on the drive's torque.** At the first sensor message and on the return from a
  hold, the torque's feed-forward is set to the torque the drive reports (the sensors'
  ``<axis>_drive_torque``: its brake's while it held) less the PID's torque then, so that
  the command the drive takes over from its brake is the torque it was applying. (Seated on
  the PID's integral instead, the planar controller's return stepped the drive's torque by
  0.46 MN m in one 5 ms sample, against 3 to 4 kN m per sample otherwise.)
* **Bumpless transfer.** The ``operator`` input [wants manual (0/1), the operator's luff angle]
  switches between the operator (``OPERATOR``) and the law (``AUTO``). Every change of source
  but the hold (start, operator, law, back from the hold) blends the old source into the new
  one over ``ramp_s`` (``reference``), so that neither the reference nor its rate nor its
  acceleration steps.
* **Limits on every command.** The reference stays within the boom's luff range
  [``luff_min``, ``luff_max``] and moves at most ``luff_rate`` per second (its rate then the
  limit's). The luff torque is saturated at ``luff_torque`` (a Drake ``Saturation`` after the
  PID, ``realtime.crane_loop``). Each tick a limit acts is counted (``status``). The limits
  are a safety stop, not a trajectory shaper: where the rate limit takes hold or lets go, the
  reference's rate steps and the PID's derivative term with it (a torque step of k_d times
  the change). The blends are sized so that they do not reach it (one pendulum period by
  default); an acceleration limit is not built.
* **Refusal to start.** The first sensor message is checked against ``Safety.ranges`` before
  the law may act. A sensor out of its range puts the controller in ``REFUSED``: the boom is
  held at its start angle for good, and ``refusal`` names the field, its value and its range.
  A loop that starts on a broken encoder or a swinging load is not started.

The supervisor runs on doubles only. It is outside every linearised loop: the stability
analysis linearises the law, not the safety layer.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from cranedrake.params import require
from cranedrake.realtime.messages import SENSORS, SENSORS_3D

#: The supervisor's modes (``status[0]``).
WAITING, AUTO, HOLD, OPERATOR, REFUSED = 0, 1, 2, 3, 4
MODES = ("waiting", "auto", "hold", "operator", "refused")

#: ASSUMPTION: the sensors' plausible ranges at the start (a sensor beyond them is broken, or
#: the load is already swinging hard): the cable within 20 deg of the vertical and slower than
#: 0.5 rad/s (in and, on the 3-D crane, out of the plane), the deck within 20 deg and the
#: MRU's sway within 5 m. A channel's check takes those of its fields.
DEFAULT_RANGES = {
    "theta": (-math.radians(20.0), math.radians(20.0)),
    "theta_dot": (-0.5, 0.5),
    "phi": (-math.radians(20.0), math.radians(20.0)),
    "phi_dot": (-0.5, 0.5),
    "roll": (-math.radians(20.0), math.radians(20.0)),
    "sway": (-5.0, 5.0),
}


@dataclass(frozen=True)
class Safety:
    """The safety layer's settings (module docstring).

    watchdog_periods: N, the sensor periods without a new message that put the controller in
        its hold (an integer >= 1).
    ramp_s: the blend from one reference source to the next [s] (> 0).
    luff_min, luff_max: the boom's luff range [rad] (0 < luff_min < luff_max < pi/2).
    luff_rate: the reference's largest rate [rad/s] (> 0, ``inf``: none).
    luff_torque: the torque command's largest magnitude [N m] (> 0, ``inf``: none).
    ranges: {sensor field: (low, high)} checked on the first message (``DEFAULT_RANGES``;
        the luff range is added for ``beta``, the slew range for ``sigma``).
    slew_min, slew_max, slew_rate, slew_torque: the same for the 3-D crane's slew drive
        (-pi <= slew_min < slew_max <= pi rad; by default the whole turn and no limit).
    sensor_period: the period the crane publishes its sensors at [s] (> 0; the message set's
        5 ms by default): the watchdog counts N of them.
    """

    luff_min: float
    luff_max: float
    watchdog_periods: int = 4
    ramp_s: float = 2.0
    luff_rate: float = math.inf
    luff_torque: float = math.inf
    ranges: dict = field(default_factory=lambda: dict(DEFAULT_RANGES))
    slew_min: float = -math.pi
    slew_max: float = math.pi
    slew_rate: float = math.inf
    slew_torque: float = math.inf
    sensor_period: float = SENSORS.period

    def __post_init__(self):
        require(isinstance(self.watchdog_periods, int) and self.watchdog_periods >= 1,
                "watchdog_periods", "an integer >= 1", self.watchdog_periods)  # fmt: skip
        require(math.isfinite(self.ramp_s) and self.ramp_s > 0, "ramp_s", "> 0 s", self.ramp_s)
        require(0 < self.luff_min < self.luff_max < math.pi / 2, "luff range",
                "0 < luff_min < luff_max < pi/2 rad", (self.luff_min, self.luff_max),
                "luff_min")  # fmt: skip
        require(-math.pi <= self.slew_min < self.slew_max <= math.pi, "slew range",
                "-pi <= slew_min < slew_max <= pi rad", (self.slew_min, self.slew_max),
                "slew_min")  # fmt: skip
        require(math.isfinite(self.sensor_period) and self.sensor_period > 0, "sensor_period",
                "> 0 s", self.sensor_period)  # fmt: skip
        for name in ("luff_rate", "luff_torque", "slew_rate", "slew_torque"):
            v = getattr(self, name)
            require(not math.isnan(v) and v > 0, name, "> 0 (inf: no limit)", v)
        known = dict.fromkeys(SENSORS.fields + SENSORS_3D.fields)
        for key, (lo, hi) in self.ranges.items():
            require(key in known, "ranges", f"sensor fields ({', '.join(known)})", key)
            require(lo < hi, f"ranges[{key}]", "(low, high) with low < high", (lo, hi), "ranges")

    @property
    def watchdog_s(self) -> float:
        """The silence that trips the watchdog [s]: N sensor periods."""
        return self.watchdog_periods * self.sensor_period

    def check_sensor_period(self, period: float) -> None:
        """Refuse, by name, a crane that publishes its sensors at another ``period`` [s] than
        the watchdog counts (it would hold between messages, or wait too long)."""
        require(abs(period - self.sensor_period) < 1e-12, "safety.sensor_period",
                f"the sensors' period ({period:g} s), so that the watchdog counts N of them",
                self.sensor_period)  # fmt: skip

    def limits(self, axis: str = "luff") -> tuple:
        """(low, high, rate) of ``axis``'s reference ("luff" or "slew")."""
        require(axis in ("luff", "slew"), "axis", "luff or slew", axis)
        return tuple(getattr(self, f"{axis}_{k}") for k in ("min", "max", "rate"))

    def torque(self, axis: str = "luff") -> float:
        """``axis``'s torque limit [N m]."""
        require(axis in ("luff", "slew"), "axis", "luff or slew", axis)
        return getattr(self, f"{axis}_torque")

    def all_ranges(self, channel=SENSORS) -> dict:
        """``ranges`` (those of ``channel``'s fields) with the luff range for ``beta`` and,
        where ``channel`` has it, the slew range for ``sigma``."""
        out = {k: v for k, v in self.ranges.items() if k in channel.fields}
        out["beta"] = (self.luff_min, self.luff_max)
        if "sigma" in channel.fields:
            out["sigma"] = (self.slew_min, self.slew_max)
        return out


def crane_safety(crane, **changes) -> Safety:
    """A planar crane's safety settings: the luff range 5-85 deg (ASSUMPTION: a luffing boom's
    stops), the drive limits of its 3-D twin's rules (``params.slewing``: the T-ACS's luff
    rate, 1.5 times the static luff moment) and blends as long as the pendulum's period (a
    blend much shorter would move the boom fast enough to set the cargo swinging), with
    ``changes``."""
    from cranedrake.params.crane3d import (
        LUFF_TORQUE_OVER_STATIC,
        TACS_LUFF_RATE,
        static_luff_moment,
    )

    base = dict(
        ramp_s=crane.cargo.period,
        luff_min=math.radians(5.0),
        luff_max=math.radians(85.0),
        luff_rate=TACS_LUFF_RATE,
        luff_torque=LUFF_TORQUE_OVER_STATIC * static_luff_moment(crane),
    )
    return Safety(**{**base, **changes})


def out_of_range(sensors, safety: Safety, channel=SENSORS):
    """The first sensor field (``channel``'s order) outside its range, as (field, value,
    (low, high)); None when every one is within."""
    ranges = safety.all_ranges(channel)
    for i, name in enumerate(channel.fields):
        if name in ranges:
            lo, hi = ranges[name]
            v = float(sensors[i])
            if not (lo <= v <= hi):  # NaN is out of range too
                return name, v, (lo, hi)
    return None


# The supervisor's state (``supervise``):
(S_MODE, S_STAMP, S_FRESH_AT, S_HOLD, S_RAMP_AT, S_OFFSET, S_REF, S_PREV, S_HOLD_AT,
 S_REFUSED, S_REFUSED_VALUE, S_LIMITED, S_FROM, S_BACK_AT, S_FEEDFORWARD,
 S_OPERATOR, S_REF_AT, S_PREV_AT) = range(18)  # fmt: skip
STATE_SIZE = 18


def start_state(luff0: float) -> np.ndarray:
    """Waiting for the first sensor message, the reference at the start angle ``luff0``."""
    x = np.zeros(STATE_SIZE)
    x[S_MODE] = WAITING
    x[S_HOLD] = x[S_REF] = x[S_PREV] = x[S_OPERATOR] = luff0
    x[S_FRESH_AT] = x[S_HOLD_AT] = x[S_RAMP_AT] = x[S_REF_AT] = x[S_PREV_AT] = -math.inf
    x[S_BACK_AT] = math.inf
    x[S_STAMP] = -math.inf  # no message yet: the first one, whatever its timestamp, is new
    x[S_REFUSED] = -1
    return x


def running_state(luff0: float, feedforward: float = 0.0, t0: float = 0.0) -> np.ndarray:
    """Already running on the law at ``t0`` (its last sensor message then), the reference at
    ``luff0``, the torque's feed-forward ``feedforward``: a controller that was on before the
    record starts (the hardware-in-the-loop check's start, as the one diagram's)."""
    x = start_state(luff0)
    x[S_MODE], x[S_FRESH_AT] = AUTO, t0
    x[S_FEEDFORWARD] = feedforward
    return x


def target(mode, x, law, operator, boom) -> tuple:
    """(beta, beta') of the source of ``mode``: the law's, the operator's, in the hold the
    boom's as measured (the PID's error then rests at zero: its integrator keeps the torque
    that held the boom, which the drive's brake took over), or the start angle (waiting,
    refused)."""
    if mode == AUTO:
        return law[0], law[1]
    if mode == OPERATOR:  # the angle the operator last asked for while holding the boom
        return x[S_OPERATOR], 0.0
    if mode == HOLD:
        return boom[0], boom[1]
    return x[S_HOLD], 0.0


def _source_from(x, law, operator, boom) -> tuple:
    """The source a blend starts from: the old mode's, the hold's as the angle the boom was
    held at when it ended (a blend from the boom's own motion would chase itself)."""
    if int(x[S_FROM]) == HOLD:
        return x[S_HOLD], 0.0
    return target(int(x[S_FROM]), x, law, operator, boom)


def reference(x, t, h, law, operator, boom, safety: Safety, axis: str = "luff") -> tuple:
    """(beta, beta', limited): the reference the supervisor in state ``x`` gives at time ``t``
    for the law's ``law`` [beta, beta', beta''], the ``operator``'s [wants manual, beta] and
    the measured ``boom`` [beta, beta'].
    After a change of source at t_s, from source a (and the offset d the reference had from
    it then: a ramp cut short) to source b, it blends them,

        r = (1 - w) (a + d) + w b,   w = 10 s^3 - 15 s^4 + 6 s^5,   s = (t - t_s) / ramp_s,

    s in [0, 1], so that the reference, its rate and its acceleration pass from the old
    source's to the new one's without a step (the PID's derivative term sees the rate: a step
    in it is a torque kick; with a boom's large k_d, a step in the acceleration is a kink in
    the torque).
    Then the reference stays within ``axis``'s range and moves at most its rate limit times h
    from the last tick's (``Safety.limits``; the luff's by default)."""
    low, high, most = safety.limits(axis)
    mode = int(x[S_MODE])
    goal, rate = target(mode, x, law, operator, boom)
    s = min(1.0, max(0.0, (t - x[S_RAMP_AT]) / safety.ramp_s))
    if s < 1.0:
        old, old_rate = _source_from(x, law, operator, boom)
        old += x[S_OFFSET]
        w = s * s * s * (10.0 + s * (6.0 * s - 15.0))
        w_dot = 30.0 * s * s * (1.0 - s) * (1.0 - s) / safety.ramp_s
        ref = (1.0 - w) * old + w * goal
        ref_rate = (1.0 - w) * old_rate + w * rate + w_dot * (goal - old)
    else:
        ref, ref_rate = goal, rate
    limited = False
    # the motion allowed since the reference the limit counts from was given: from the last
    # tick's, a tick's worth (or, evaluated before this tick's update, the time since)
    step = most * max(h, t - x[S_PREV_AT])
    if abs(ref - x[S_PREV]) > step:  # moving at the limit: its rate is the limit's
        ref, limited = x[S_PREV] + math.copysign(step, ref - x[S_PREV]), True
        ref_rate = math.copysign(most, ref - x[S_PREV])
    if not (low <= ref <= high):
        ref, ref_rate, limited = min(max(ref, low), high), 0.0, True
    if abs(ref_rate) > most:
        ref_rate, limited = math.copysign(most, ref_rate), True
    return ref, ref_rate, limited


def supervise(x, t, h, law, boom, received, sensors, operator, safety: Safety,
              refill: float = 0.0, pid_torque: float | None = None, axis: str = "luff",
              channel=SENSORS) -> np.ndarray:  # fmt: skip
    """The supervisor's state after the tick at time ``t`` (period ``h``; module docstring):
    ``law`` the law's [beta, beta', beta''], ``boom`` the measured [beta, beta'],
    ``received`` [the last sensor message's timestamp, whether one has arrived], ``sensors``
    its fields, ``operator`` [wants manual, the operator's beta]; ``refill`` [s] the law's
    delay: after a hold the law is taken up again only once the sensors have been back that
    long, so that its delay line holds no sample of the silence; ``pid_torque`` the PID's
    torque before the feed-forward at this tick: at the first message and on the return from
    a hold the feed-forward becomes the drive's reported torque less it (module docstring;
    None: the feed-forward is left as it is). ``axis`` ("luff" or "slew") picks the limits
    (``Safety.limits``) and the drive's torque field, and ``channel`` is the sensor channel
    ``sensors`` are the fields of."""
    x = np.array(x, dtype=float)
    mode = int(x[S_MODE])
    arrived = received[1] > 0.5
    if arrived and received[0] != x[S_STAMP]:
        x[S_STAMP], x[S_FRESH_AT] = received[0], t
    silent = arrived and (t - x[S_FRESH_AT]) > safety.watchdog_s + 1e-9
    wanted = OPERATOR if operator[0] > 0.5 else AUTO
    if wanted == OPERATOR:  # a panel that lets go says nothing more about the angle
        x[S_OPERATOR] = operator[1]

    def seat():  # the command the drive takes over: the torque it applies now
        name = f"{axis}_drive_torque"
        if pid_torque is not None and name in channel.fields:
            x[S_FEEDFORWARD] = sensors[channel.fields.index(name)] - pid_torque

    def switch(to):
        # the reference the old source would give now (not the last tick's: a tick's motion
        # lost at the switch is a step), then blended from there
        before = x.copy()
        before[S_PREV], before[S_PREV_AT] = x[S_REF], x[S_REF_AT]
        now = reference(before, t, h, law, operator, boom, safety, axis)[0]
        if int(x[S_MODE]) == HOLD:
            x[S_HOLD] = boom[0]  # where the brake holds it now
        x[S_FROM], x[S_MODE], x[S_RAMP_AT] = x[S_MODE], to, t
        x[S_OFFSET] = now - _source_from(x, law, operator, boom)[0]

    if mode == WAITING and arrived:
        bad = out_of_range(sensors, safety, channel)
        if bad is not None:
            x[S_MODE], x[S_REFUSED] = REFUSED, channel.fields.index(bad[0])
            x[S_REFUSED_VALUE] = bad[1]
        else:
            seat()
            switch(wanted)
    elif mode in (AUTO, OPERATOR) and silent:
        # at once, not blended: a safe stop, the drive on its brake (its command ignored),
        # the reference on the measured angle so that the PID's error rests at zero
        switch(HOLD)
        x[S_HOLD], x[S_HOLD_AT], x[S_RAMP_AT] = boom[0], t, -math.inf
    elif mode == HOLD and not silent:
        x[S_BACK_AT] = min(x[S_BACK_AT], t)
        if t - x[S_BACK_AT] >= refill - 1e-9:
            seat()
            switch(wanted)
            x[S_BACK_AT] = math.inf
    elif mode == HOLD:  # silent again before the law was taken up
        x[S_BACK_AT] = math.inf
    elif mode in (AUTO, OPERATOR) and mode != wanted:
        switch(wanted)
    x[S_PREV], x[S_PREV_AT] = x[S_REF], x[S_REF_AT]
    ref, _, limited = reference(x, t, h, law, operator, boom, safety, axis)
    x[S_REF], x[S_REF_AT] = ref, t
    x[S_LIMITED] += 1.0 if limited else 0.0
    return x


class Supervisor(LeafSystem):
    """The safety layer as a LeafSystem (module docstring), updated every ``period`` [s];
    ``luff0`` the drive's start angle, ``refill`` the law's delay, ``axis`` the drive and
    ``channel`` the sensor channel (``supervise``). The 3-D crane has one per drive
    (``realtime.crane3d_loop``), each with its own hold; both read the same sensor messages,
    so their watchdogs trip together.

    Input ports: ``law_reference`` [beta, beta', beta''], ``boom`` [beta, beta'] (the
    drive's encoder), ``received`` [timestamp, arrived] and ``sensors`` (``channel``'s
    fields) of the sensor channel, ``operator`` [wants manual, the operator's angle]
    (unconnected: the law), ``pid_torque`` [the drive's PID's torque before the feed-forward]
    (unconnected: the feed-forward is never seated; read at the updates only, so that the
    PID can follow ``reference`` without an algebraic loop).
    Output ports: ``reference`` [beta, beta', 0] for the boom's PID; ``status`` [mode,
    seconds since the last new sensor message, when the hold began (-inf: never), refused
    field's index (-1: none), ticks a limit acted]; ``hold`` [1 when the controller is not
    driving the boom (waiting, hold, refused): the command's ``hold`` field, the drive's
    brake]; ``feedforward`` [added to the PID's torque: seated on the drive's reported torque
    at the first sensor message and on the return from a hold].
    """

    def __init__(self, safety: Safety, period: float, luff0: float, refill: float = 0.0,
                 axis: str = "luff", channel=SENSORS):  # fmt: skip
        super().__init__()
        self.axis, self.channel = axis, channel
        require(isinstance(safety, Safety), "safety", "a realtime.supervisor.Safety", safety)
        safety.limits(axis)  # an unknown axis refused by name
        require(math.isfinite(period) and period > 0, "period", "> 0 s", period)
        require(math.isfinite(refill) and refill >= 0, "refill", ">= 0 s", refill)
        self.safety, self.period, self.refill = safety, period, refill
        self.law_input = self.DeclareVectorInputPort("law_reference", 3)
        self.boom_input = self.DeclareVectorInputPort("boom", 2)
        self.received_input = self.DeclareVectorInputPort("received", 2)
        self.sensors_input = self.DeclareVectorInputPort("sensors", channel.size)
        self.operator_input = self.DeclareVectorInputPort("operator", 2)
        self.pid_torque_input = self.DeclareVectorInputPort("pid_torque", 1)
        self._state = self.DeclareDiscreteState(start_state(luff0))
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)
        inputs = (self.law_input, self.boom_input, self.operator_input)
        self.DeclareVectorOutputPort("reference", 3, self._reference,
                                     {self.xd_ticket(), self.time_ticket(),
                                      *(p.ticket() for p in inputs)})  # fmt: skip
        self.DeclareVectorOutputPort("status", 5, self._status,
                                     {self.xd_ticket(), self.time_ticket()})  # fmt: skip
        self.DeclareVectorOutputPort("hold", 1, self._hold, {self.xd_ticket()})
        self.DeclareVectorOutputPort("feedforward", 1, self._feedforward, {self.xd_ticket()})

    def _update(self, context, state):
        operator = self._operator(context)
        x = supervise(
            context.get_discrete_state(self._state).get_value(),
            context.get_time(),
            self.period,
            self.law_input.Eval(context),
            self.boom_input.Eval(context),
            self.received_input.Eval(context),
            self.sensors_input.Eval(context),
            operator,
            self.safety,
            self.refill,
            pid_torque=self._pid_torque(context),
            axis=self.axis,
            channel=self.channel,
        )
        state.get_mutable_vector(self._state).SetFromVector(x)

    def _x(self, context):
        return context.get_discrete_state(self._state).get_value()

    def _pid_torque(self, context):
        p = self.pid_torque_input
        return float(p.Eval(context)[0]) if p.HasValue(context) else None

    def _operator(self, context):
        op = self.operator_input
        return op.Eval(context) if op.HasValue(context) else np.zeros(2)

    def _reference(self, context, output: BasicVector):
        ref, rate, _ = reference(self._x(context), context.get_time(), self.period,
                                 self.law_input.Eval(context), self._operator(context),
                                 self.boom_input.Eval(context), self.safety,
                                 self.axis)  # fmt: skip
        output.SetFromVector([ref, rate, 0.0])

    def _status(self, context, output: BasicVector):
        x = self._x(context)
        quiet = context.get_time() - x[S_FRESH_AT] if np.isfinite(x[S_FRESH_AT]) else -1.0
        output.SetFromVector([x[S_MODE], quiet, x[S_HOLD_AT], x[S_REFUSED], x[S_LIMITED]])

    def _feedforward(self, context, output: BasicVector):
        output.SetFromVector([self._x(context)[S_FEEDFORWARD]])

    def _hold(self, context, output: BasicVector):
        output.SetFromVector([0.0 if int(self._x(context)[S_MODE]) in (AUTO, OPERATOR) else 1.0])

    def refusal(self, context) -> str | None:
        """Why the controller refused to start (the field, its value and its range), or None."""
        return refusal_text(self._x(context), self.safety, self.channel)


def refusal_text(x, safety: Safety, channel=SENSORS) -> str | None:
    """The refusal of a supervisor's state ``x`` (``Supervisor.refusal``) on ``channel``."""
    if int(x[S_MODE]) != REFUSED:
        return None
    i = int(x[S_REFUSED])
    name, unit = channel.fields[i], channel.units[i]
    lo, hi = safety.all_ranges(channel)[name]
    return (f"the controller refused to start: sensor {name} = {x[S_REFUSED_VALUE]:.6g} {unit} "
            f"is outside its range [{lo:.6g}, {hi:.6g}] {unit}")  # fmt: skip
