"""The cargo as a rigid body and its contact with a deck (issue 28, the landing on a lighter).

``Container``: the thesis's 20 ft container (section 6.2 and the scale model's section: "8 ft
high by 8 ft wide by 20 feet long", 44,800 lb), with its contact: a compliant point contact at
each of its four bottom corners (Drake's advice for a box resting on a face: a corner sphere
each, ``builders.landing_scene``), Hunt and Crossley's law (``physics.hoist.one_sided_force``)
and Coulomb friction.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

from cranedrake.params._checks import require
from cranedrake.params.crane import DelayedFeedback
from cranedrake.units import ft, lb

#: ASSUMPTION: a corner's contact stiffness [N/m]: a steel corner casting on a steel or timber
#: deck, so that the container, resting, sinks about 1 mm (m g / (4 k) = 0.5 mm at 1e8 N/m).
CORNER_STIFFNESS = 1.0e8
#: ASSUMPTION: the corners' Hunt and Crossley dissipation [s/m]: a coefficient of
#: restitution of 0.5 at a 1 m/s touchdown (0.71 at 0.5 m/s, 0.36 at 2 m/s:
#: ``physics.hoist.restitution``); a landed container bounces little.
CORNER_DISSIPATION = 1.43
#: ASSUMPTION: the friction of a container's corner castings on a deck, static and sliding
#: (steel on wet steel; dunnage or timber decks give more).
DECK_FRICTION = 0.3


@dataclass(frozen=True)
class Container:
    """A box cargo: ``length`` x ``width`` x ``height`` [m] (length along the boom's plane's
    normal when hoisted), ``mass`` [kg] (uniform density), and its corners' contact: the
    ``corner_stiffness`` [N/m], ``corner_dissipation`` [s/m] (Hunt and Crossley's d) and
    ``friction`` (static and sliding). The thesis's: ``Container()``."""

    length: float = ft(20.0)  # 20 ft
    width: float = ft(8.0)  # 8 ft
    height: float = ft(8.0)  # 8 ft
    mass: float = lb(44_800.0)  # 44,800 lb (section 6.2)
    corner_stiffness: float = CORNER_STIFFNESS
    corner_dissipation: float = CORNER_DISSIPATION
    friction: float = DECK_FRICTION

    def __post_init__(self):
        for name in ("length", "width", "height"):
            v = getattr(self, name)
            require(math.isfinite(v) and 0.1 <= v <= 50.0, name, "in [0.1, 50] m", v)
        require(
            math.isfinite(self.mass) and 1.0 <= self.mass <= 1e6,
            "mass",
            "in [1, 1e6] kg",
            self.mass,
        )
        require(
            math.isfinite(self.corner_stiffness) and 1e3 <= self.corner_stiffness <= 1e11,
            "corner_stiffness",
            "in [1e3, 1e11] N/m",
            self.corner_stiffness,
        )
        require(
            math.isfinite(self.corner_dissipation) and 0 <= self.corner_dissipation <= 100.0,
            "corner_dissipation",
            "in [0, 100] s/m",
            self.corner_dissipation,
        )
        require(
            math.isfinite(self.friction) and 0 <= self.friction <= 2.0,
            "friction",
            "in [0, 2]",
            self.friction,
        )


#: ASSUMPTION: the hoist rope's axial rigidity EA [N], as the reeving makes it act on the
#: hook: about 28 mm of six-strand steel wire rope (metallic area 3.7e-4 m^2 at an apparent
#: modulus of 100 GPa: 3.7e7 N) on a single fall, rounded up. The thesis gives no hoist.
ROPE_EA = 5.0e7
#: ASSUMPTION: the hoist winch of a 30 LT ship crane: 0.5 m/s (30 m/min) at full load,
#: 0.5 m/s^2, and the speed loop's gain [1/s].
WINCH_SPEED = 0.5
WINCH_ACCELERATION = 0.5
WINCH_GAIN = 5.0


@dataclass(frozen=True)
class Hoist:
    """The hoist: the rope's axial rigidity ``ea`` [N] and damping ratio, the winch's speed
    [m/s], acceleration [m/s^2] and speed-loop gain [1/s] (``physics.landing``)."""

    ea: float = ROPE_EA
    damping_ratio: float = 0.02  # physics.hoist.ROPE_DAMPING_RATIO
    winch_speed: float = WINCH_SPEED
    winch_acceleration: float = WINCH_ACCELERATION
    winch_gain: float = WINCH_GAIN

    def __post_init__(self):
        require(math.isfinite(self.ea) and 1e4 <= self.ea <= 1e11, "ea", "in [1e4, 1e11] N",
                self.ea)  # fmt: skip
        require(
            math.isfinite(self.damping_ratio) and 0 <= self.damping_ratio < 1,
            "damping_ratio",
            "in [0, 1)",
            self.damping_ratio,
        )
        for name, top, unit in (
            ("winch_speed", 5.0, "m/s"),
            ("winch_acceleration", 5.0, "m/s^2"),
            ("winch_gain", 100.0, "1/s"),
        ):
            v = getattr(self, name)
            require(math.isfinite(v) and 0 < v <= top, name, f"in (0, {top:g}] {unit}", v)


class LandingNumbers(NamedTuple):
    """The reduced model's numbers as plain floats (``physics.landing.planar_derivatives``;
    numba takes a NamedTuple)."""

    mass: float
    height: float
    gravity: float
    ea: float
    rope_damping_ratio: float
    corners: float
    corner_stiffness: float
    corner_dissipation: float
    friction: float
    winch_speed: float
    winch_acceleration: float
    winch_gain: float
    k_r: float = 0.0  # the air's drag, rho C_D A / 2 [kg/m] (params.wind.CargoDrag)
    k_t: float = 0.0
    k_v: float = 0.0


def corner_contact(container: Container) -> tuple[float, float]:
    """(k, d) of one corner on the deck: Drake combines two materials in contact as springs in
    series, k_1 k_2 / (k_1 + k_2), and their dissipations weighted by the other's stiffness;
    with the deck's material the container's (``builders.landing_scene``), k / 2 and d."""
    return 0.5 * container.corner_stiffness, container.corner_dissipation


def landing_numbers(container: Container, hoist: Hoist, gravity: float,
                    drag=None) -> LandingNumbers:  # fmt: skip
    """The numbers of a container on a hoist, its four corners landing together
    (``corner_contact``), in the air's ``drag`` (a ``params.wind.CargoDrag``; None: none)."""
    k, d = corner_contact(container)
    k_r, k_t, k_v = (0.0, 0.0, 0.0) if drag is None else drag.coefficients
    return LandingNumbers(
        mass=container.mass,
        height=container.height,
        gravity=gravity,
        ea=hoist.ea,
        rope_damping_ratio=hoist.damping_ratio,
        corners=4.0,
        corner_stiffness=k,
        corner_dissipation=d,
        friction=container.friction,
        winch_speed=hoist.winch_speed,
        winch_acceleration=hoist.winch_acceleration,
        winch_gain=hoist.winch_gain,
        k_r=k_r,
        k_t=k_t,
        k_v=k_v,
    )


#: The landing routine's modes: ``naive`` lowers at the descent speed from the start and
#: lifts at the lift speed once its dwell is over; ``routine`` waits at the hover height for
#: the predicted moment of the lowest touchdown speed, and on the deck for the predicted
#: moment of a lift-off without a re-hit (``cranedrake.landing.routine``); ``routine_ahc``
#: hovers to measure, then descends and lifts with active heave compensation (the winch
#: cancels the measured relative motion, within its limits).
MODES = ("naive", "routine", "routine_ahc")


@dataclass(frozen=True)
class LandingRoutine:
    """The landing routine's settings (``cranedrake.landing.routine``): its ``mode``
    (``MODES``), the ``hover_height`` [m] of the cargo's bottom above the deck's mean where it
    waits, the ``descent_speed`` [m/s] it lowers at (at most the winch's), the ``slack`` [m]
    it pays out after touchdown, its control ``period`` [s], the predictor's sample period,
    order and fitting window [s], the longest wait [s] (at the hover height, and on the deck
    for the lift), how close to the best predicted touchdown (or separation) speed [m/s] the
    moment must be to go, how far ahead [s] it weighs the moments to start; then whether it
    lifts the cargo off again (``lift_off``), after ``dwell_s`` [s] on the deck, at
    ``lift_speed`` [m/s]; and whether the relative motion was measured for ``window_s``
    before the start (``measured_before``: the motion reference units run before the lift
    begins, so the routine need not wait to fill its record) (ASSUMPTION: the defaults;
    docs/landing.md)."""

    mode: str = "routine"
    hover_height: float = 2.0
    descent_speed: float = 0.25
    slack: float = 2.0
    period: float = 0.1
    predictor_period: float = 0.5
    predictor_order: int = 20
    window_s: float = 120.0
    max_wait_s: float = 600.0
    go_margin: float = 0.05
    lookahead_s: float = 10.0
    lift_off: bool = True
    dwell_s: float = 20.0
    lift_speed: float = 0.5
    measured_before: bool = True

    def __post_init__(self):
        require(self.mode in MODES, "mode", " | ".join(MODES), self.mode)
        for name, lo, hi, unit in (
            ("hover_height", 0.1, 50.0, "m"),
            ("descent_speed", 0.01, 5.0, "m/s"),
            ("slack", 0.0, 50.0, "m"),
            ("period", 1e-3, 1.0, "s"),
            ("predictor_period", 1e-2, 5.0, "s"),
            ("window_s", 10.0, 3600.0, "s"),
            ("max_wait_s", 0.0, 3600.0, "s"),
            ("go_margin", 0.0, 5.0, "m/s"),
            ("lookahead_s", 0.0, 60.0, "s"),
            ("dwell_s", 0.0, 3600.0, "s"),
            ("lift_speed", 0.01, 5.0, "m/s"),
        ):
            v = getattr(self, name)
            require(math.isfinite(v) and lo <= v <= hi, name, f"in [{lo:g}, {hi:g}] {unit}", v)
        for name in ("lift_off", "measured_before"):
            v = getattr(self, name)
            require(isinstance(v, bool), name, "true or false", v)
        ratio = self.predictor_period / self.period
        require(
            abs(ratio - round(ratio)) < 1e-9,
            "predictor_period",
            f"a whole number of control periods ({self.period:g} s)",
            self.predictor_period,
        )
        samples = int(round(self.window_s / self.predictor_period))
        require(
            isinstance(self.predictor_order, int) and 1 <= self.predictor_order <= samples // 4,
            "predictor_order",
            f"an integer in [1, {samples // 4}] (a quarter of the window's samples)",
            self.predictor_order,
        )

    @property
    def window_samples(self) -> int:
        return int(round(self.window_s / self.predictor_period))

    @property
    def decimation(self) -> int:
        return int(round(self.predictor_period / self.period))


#: ASSUMPTION: the luff drive's position-loop gain [1/s] while it damps the swing of a
#: landing: its speed loop follows the reference's rate plus this gain times the angle's error
#: (a time constant of 0.5 s, against the pendulum's 9-11 s period).
LUFF_SERVO_GAIN = 2.0


@dataclass(frozen=True)
class LandingSwing:
    """The in-plane swing law in a landing's loop (``physics.landing.landing_luff``): the
    thesis's delayed cable-angle feedback (eq 5.4, ``feedback``: k, tau, h and the
    cancellation w of the ship's measured roll and sway) on the luff of a boom of
    ``boom_length`` [m] at its nominal luff angle ``luff`` [rad] (the one that puts the tip at
    the scene's place), its drive a speed loop limited to ``luff_rate`` [rad/s] that follows
    the law's reference with the position gain ``servo_gain`` [1/s]. The law's l is the
    paid-out length (the winch's encoder), so that k l follows the hoist. ``scale_delay``:
    the delay follows the pendulum's period as the rope pays out, tau(L) = tau sqrt(L / L_h)
    with tau the feedback's at L_h, the rope's length halfway down
    (``builders.landing.halfway_length``; ``systems.ScheduledDelayLine``, the 3-D crane's
    ``scale_delay_with_period``); False: tau fixed."""

    feedback: DelayedFeedback
    boom_length: float
    luff: float
    luff_rate: float = 0.05  # params.crane3d.TACS_LUFF_RATE
    servo_gain: float = LUFF_SERVO_GAIN
    scale_delay: bool = False

    def __post_init__(self):
        require(isinstance(self.feedback, DelayedFeedback), "feedback",
                "a params.DelayedFeedback", type(self.feedback).__name__)  # fmt: skip
        require(math.isfinite(self.boom_length) and 1.0 <= self.boom_length <= 200.0,
                "boom_length", "in [1, 200] m", self.boom_length)  # fmt: skip
        require(math.isfinite(self.luff) and 0.0 < self.luff < math.pi / 2, "luff",
                "in (0, pi/2) rad (the boom above the horizontal)", self.luff)  # fmt: skip
        require(math.isfinite(self.luff_rate) and 0.0 < self.luff_rate <= 1.0, "luff_rate",
                "in (0, 1] rad/s", self.luff_rate)  # fmt: skip
        require(math.isfinite(self.servo_gain) and 0.0 < self.servo_gain <= 100.0,
                "servo_gain", "in (0, 100] 1/s", self.servo_gain)  # fmt: skip
        require(isinstance(self.scale_delay, bool), "scale_delay", "true or false",
                self.scale_delay)  # fmt: skip


class SwingNumbers(NamedTuple):
    """``LandingSwing`` with the scene's geometry as plain floats (``physics.landing``;
    numba takes a NamedTuple): ``on`` (1: the law drives the luff, 0: the boom held at its
    nominal luff), k, the tip's nominal outreach x_0 [m], the pivot's distance d [m] and angle
    phi [rad] from the crane ship's centre of gravity in the crane's plane, the boom's length
    and nominal luff, w, whether the law cancels the sway (1.0 / 0.0), the luff's rate limit and
    the servo's gain; the length ``delay_length`` [m] at which the delay is the feedback's
    (0: the delay fixed, ``LandingSwing.scale_delay`` off); the rope's tension [N] below which
    the feedback waits (``physics.landing.load_gate``; 0: it never waits)."""

    on: float
    gain: float
    x0: float
    d: float
    phi: float
    boom_length: float
    luff: float
    weight: float
    cancel_translation: float
    luff_rate: float
    servo_gain: float
    delay_length: float = 0.0
    gate_tension: float = 0.0


#: A landing without the swing law: the boom held at its luff (the numbers are then unread).
SWING_OFF = SwingNumbers(0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.5, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0)


def swing_numbers(swing: LandingSwing | None, tip_x: float, tip_y: float,
                  halfway: float = 0.0, gate_tension: float = 0.0) -> SwingNumbers:  # fmt: skip
    """The law's numbers for the boom tip at (``tip_x``, ``tip_y``) in the crane's plane from
    the crane ship's centre of gravity: the pivot is the tip less the boom at its nominal
    luff, (x_P - L cos beta_0, y_P - L sin beta_0) = d (cos phi, sin phi); ``halfway`` [m]: the
    rope's length halfway down, where a scaled delay is the feedback's; ``gate_tension`` [N]:
    the load cell's reading below which the feedback waits."""
    if swing is None:
        return SWING_OFF
    f = swing.feedback
    px = tip_x - swing.boom_length * math.cos(swing.luff)
    py = tip_y - swing.boom_length * math.sin(swing.luff)
    return SwingNumbers(
        on=1.0, gain=f.gain, x0=tip_x, d=math.hypot(px, py), phi=math.atan2(py, px),
        boom_length=swing.boom_length, luff=swing.luff, weight=f.cancellation,
        cancel_translation=1.0 if f.cancel_translation else 0.0, luff_rate=swing.luff_rate,
        servo_gain=swing.servo_gain, delay_length=halfway if swing.scale_delay else 0.0,
        gate_tension=gate_tension,
    )  # fmt: skip
