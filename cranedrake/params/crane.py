"""The planar crane: cargo, boom, the boom's PID, and the delayed-feedback law's parameters.

All values are SI. Geometry of the planar crane (thesis Fig 5.4). The ship rolls by ``alpha``
about its centre of gravity CG, which heaves by ``h``; the inertial frame has its origin on
the vertical line through CG, x horizontal (positive outboard, over the side where the boom
reaches), y up. The boom pivot O sits at distance ``d`` from CG, on a line at angle ``phi``
above the deck; the boom makes the angle ``beta`` with the deck, so that (eq 5.12)

    x_p = d cos(phi + alpha) + L cos(beta + alpha).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

from cranedrake.params._checks import finite as _finite
from cranedrake.params._checks import require, whole_multiple
from cranedrake.units import THESIS_GRAVITY


@dataclass(frozen=True)
class Cargo:
    """The hoisted load as a planar pendulum (thesis section 5.1, Fig 5.1).

    cable_length: l, boom tip to the load's centre of gravity [m], in [MIN_CABLE_LENGTH,
        MAX_CABLE_LENGTH]: from a 5 cm laboratory pendulum (T = 0.45 s) to a 1 km hoist
        (T = 63 s); beyond, the model's rigid, massless cable is no model of the cable.
    damping: mu [1/s], with 2 mu = C_D / m, the linear drag of eq 5.2 (>= 0).
    mass: m [kg] (> 0). Only the coupled boom-cargo plant needs it.
    gravity: g [m/s^2] (> 0). The presets use the thesis's 32.2 ft/s^2.
    """

    MIN_CABLE_LENGTH = 0.05
    MAX_CABLE_LENGTH = 1000.0

    cable_length: float
    damping: float
    mass: float
    gravity: float = THESIS_GRAVITY

    def __post_init__(self):
        require(
            _finite(self.cable_length)
            and self.MIN_CABLE_LENGTH <= self.cable_length <= self.MAX_CABLE_LENGTH,
            "cable_length",
            f"a length in [{self.MIN_CABLE_LENGTH:g}, "
            f"{self.MAX_CABLE_LENGTH:g}] m (a 5 cm laboratory pendulum to a 1 km hoist)",
            self.cable_length,
        )
        require(
            _finite(self.damping) and self.damping >= 0,
            "damping (mu)",
            "finite and >= 0 1/s",
            self.damping,
            "damping",
        )
        require(_finite(self.mass) and self.mass > 0, "cargo mass", "> 0 kg", self.mass, "mass")
        require(_finite(self.gravity) and self.gravity > 0, "gravity", "> 0 m/s^2", self.gravity)

    @property
    def natural_frequency(self) -> float:
        """Linear natural frequency w0 = sqrt(g / l) [rad/s]."""
        return math.sqrt(self.gravity / self.cable_length)

    @property
    def natural_frequency_hz(self) -> float:
        return self.natural_frequency / (2 * math.pi)

    @property
    def period(self) -> float:
        """Small-amplitude period T = 2 pi sqrt(l / g) [s]."""
        return 2 * math.pi / self.natural_frequency


@dataclass(frozen=True)
class Boom:
    """A rigid boom pivoting on the deck (thesis Fig 5.4, section 6.1).

    pivot_distance: d, ship CG to the boom pivot [m] (> 0).
    pivot_angle: phi, elevation of the CG-to-pivot line above the deck [rad].
    length: L, pivot to tip [m] (> 0).
    luff_angle: beta_0, the nominal boom angle relative to the deck [rad], in (0, pi/2).
    mass: m_b [kg] (> 0); the centre of mass is at L/2 (uniform beam, section 6.1).
    inertia: I_c, moment of inertia about the boom's centre of mass [kg m^2] (> 0);
        ``None`` means a uniform slender beam, m_b L^2 / 12.
    """

    pivot_distance: float
    pivot_angle: float
    length: float
    luff_angle: float
    mass: float
    inertia: float | None = None

    def __post_init__(self):
        require(
            _finite(self.pivot_distance) and self.pivot_distance > 0,
            "pivot_distance (d)",
            "> 0 m",
            self.pivot_distance,
        )
        require(
            _finite(self.pivot_angle) and abs(self.pivot_angle) < math.pi,
            "pivot_angle (phi)",
            "in (-pi, pi) rad",
            self.pivot_angle,
        )
        require(_finite(self.length) and self.length > 0, "boom length (L)", "> 0 m", self.length)
        require(
            _finite(self.luff_angle) and 0 < self.luff_angle < math.pi / 2,
            "luff_angle (beta_0)",
            "in (0, pi/2) rad",
            self.luff_angle,
            "luff_angle",
        )
        require(_finite(self.mass) and self.mass > 0, "boom mass", "> 0 kg", self.mass, "mass")
        if self.inertia is None:
            object.__setattr__(self, "inertia", self.mass * self.length**2 / 12.0)
        require(
            _finite(self.inertia) and self.inertia > 0, "boom inertia", "> 0 kg m^2", self.inertia
        )

    @classmethod
    def from_offsets(cls, outboard: float, height: float, **kwargs) -> Boom:
        """Place the pivot by its outboard and vertical offsets from the ship's CG [m]."""
        return cls(
            pivot_distance=math.hypot(outboard, height),
            pivot_angle=math.atan2(height, outboard),
            **kwargs,
        )

    @property
    def inertia_about_pivot(self) -> float:
        """I_O = I_c + m_b (L/2)^2 [kg m^2]."""
        return self.inertia + self.mass * (self.length / 2) ** 2

    @property
    def nominal_tip_x(self) -> float:
        """x_0: the tip's inertial x at the nominal luff angle on a level ship (eq 5.12) [m]."""
        return self.pivot_distance * math.cos(self.pivot_angle) + self.length * math.cos(
            self.luff_angle
        )

    @property
    def nominal_tip_height(self) -> float:
        """H: the tip's height above the centre of gravity at the nominal luff angle on a
        level ship (eq 5.12's vertical twin) [m]; -H is d x_p / d alpha at alpha = 0."""
        return self.pivot_distance * math.sin(self.pivot_angle) + self.length * math.sin(
            self.luff_angle
        )


@dataclass(frozen=True)
class PidGains:
    """Gains of the boom PID, torque = kp e + ki int(e) + kd de/dt [N m/rad, N m/(rad s), N m
    s/rad]."""

    kp: float
    ki: float
    kd: float

    def __post_init__(self):
        for name in ("kp", "ki", "kd"):
            v = getattr(self, name)
            require(_finite(v) and v >= 0, f"boom PID gain {name}", "finite and >= 0", v)

    @classmethod
    def triple_pole(cls, inertia: float, pole: float) -> PidGains:
        """Place all three closed-loop poles of I s^3 + kd s^2 + kp s + ki at s = -pole.

        For a pure inertia I driven by the PID with the reference rate fed to the derivative
        term, the error transfer function is s^3 / (s + pole)^3: at the pendulum frequency
        w0 = pole / 5 the boom lags its reference by under 1 %.
        """
        require(_finite(inertia) and inertia > 0, "inertia", "> 0 kg m^2", inertia)
        require(_finite(pole) and pole > 0, "pole", "> 0 rad/s", pole)
        return cls(kp=3 * inertia * pole**2, ki=inertia * pole**3, kd=3 * inertia * pole)

    @classmethod
    def double_pole_pd(cls, inertia: float, pole: float) -> PidGains:
        """A PD (ki = 0) with both closed-loop poles of I s^2 + kd s + kp at s = -pole:
        kp = I pole^2, kd = 2 I pole. Without an integral a held axis is passive: its
        compliance (a spring and a damper) takes energy from a swinging load, never gives it
        (a PID's integral term feeds a slow swing: ``crane3d_stability``)."""
        require(_finite(inertia) and inertia > 0, "inertia", "> 0 kg m^2", inertia)
        require(_finite(pole) and pole > 0, "pole", "> 0 rad/s", pole)
        return cls(kp=inertia * pole**2, ki=0.0, kd=2 * inertia * pole)


class PlanarNumbers(NamedTuple):
    """The planar crane's parameters as plain floats, for the physics functions, which run
    unchanged on floats, AutoDiffXd, numpy arrays over lanes and compiled by numba (a dataclass
    cannot enter a compiled function; a NamedTuple of floats can). ``Crane.numbers``.

    d, phi, L: pivot distance and angle, boom length; m_b, I_O: boom mass and inertia about the
    pivot; m, l, mu, g: cargo mass, cable length, damping, gravity (SI)."""

    d: float
    phi: float
    L: float
    m_b: float
    I_O: float
    m: float
    l: float
    mu: float
    g: float


@dataclass(frozen=True)
class Crane:
    """A ship-mounted crane: boom, cargo and the boom's PID."""

    boom: Boom
    cargo: Cargo
    pid: PidGains

    @property
    def numbers(self) -> PlanarNumbers:
        """The parameters the physics functions take (``PlanarNumbers``)."""
        b, c = self.boom, self.cargo
        return PlanarNumbers(
            b.pivot_distance,
            b.pivot_angle,
            b.length,
            b.mass,
            b.inertia_about_pivot,
            c.mass,
            c.cable_length,
            c.damping,
            c.gravity,
        )

    @property
    def effective_boom_inertia(self) -> float:
        """Inertia the luff torque sees at the nominal pose, cargo hanging free [kg m^2].

        The Schur complement of the boom-cargo mass matrix at theta = 0:
        I_O + m L^2 cos^2(beta_0) (the cargo follows the tip vertically, not sideways).
        """
        b = self.boom
        return b.inertia_about_pivot + self.cargo.mass * (b.length * math.cos(b.luff_angle)) ** 2


@dataclass(frozen=True)
class DelayedFeedback:
    """The time-delayed cable-angle feedback of eq 5.4: x_p = x_0 + k l sin(theta(t - tau)).

    gain: k, with |k| < 1 (for |k| >= 1 the neutral delay equation 5.6 has roots with
        Re s >= ln|k| / tau >= 0: it is not strongly stable).
    delay: tau [s] (> 0), a whole number of sample periods.
    sample_period: h [s] (> 0), the period at which the cable angle is sampled into the delay
        line. The sampled value is held for one period, so the feedback lags the continuous
        angle by tau to tau + h (tau + h/2 on average).
    cancellation: the weight w in [0, 1] of the ship's measured motion in the law
        (``kinematics.feedback_boom_reference``): 1 (the thesis's) cancels it in full, the tip's
        inertial motion then the feedback alone; 0 acts in the ship's coordinates.
    cancel_translation: the law also cancels the ship's measured horizontal translation at
        the crane (the sway; the surge too in 3-D), as a motion reference unit measures it;
        False is the thesis's law, which measures the roll (and pitch and yaw in 3-D) alone.
    """

    MIN_SAMPLE_PERIOD = 1e-4
    MAX_SAMPLE_PERIOD = 1.0
    MAX_DELAY_SAMPLES = 100_000

    gain: float
    delay: float
    sample_period: float = 0.01
    cancellation: float = 1.0
    cancel_translation: bool = False

    def __post_init__(self):
        require(
            _finite(self.cancellation) and 0.0 <= self.cancellation <= 1.0,
            "cancellation weight w",
            "in [0, 1] (0: the feedback in the ship's coordinates, 1: the ship's measured "
            "motion cancelled in full)",
            self.cancellation,
            "cancellation",
        )
        require(
            isinstance(self.cancel_translation, bool),
            "cancel_translation",
            "true or false",
            self.cancel_translation,
            "cancel_translation",
        )
        require(
            _finite(self.gain) and abs(self.gain) < 1, "gain k", "in (-1, 1)", self.gain, "gain"
        )
        require(
            _finite(self.sample_period)
            and self.MIN_SAMPLE_PERIOD <= self.sample_period <= self.MAX_SAMPLE_PERIOD,
            "sample_period h",
            f"in [{self.MIN_SAMPLE_PERIOD:g}, {self.MAX_SAMPLE_PERIOD:g}] s "
            "(a controller computer loops at 0.1 ms to 1 s)",
            self.sample_period,
            "sample_period",
        )
        require(
            _finite(self.delay) and self.delay > 0,
            "delay tau",
            "finite and > 0 s",
            self.delay,
            "delay",
        )
        steps = self.delay / self.sample_period
        require(
            steps <= self.MAX_DELAY_SAMPLES,
            "delay tau",
            f"at most {self.MAX_DELAY_SAMPLES} "
            f"sample periods h = {self.sample_period} s (the delay line holds them all and "
            f"shifts them every period); for longer delays sample more coarsely",
            self.delay,
            "delay",
        )
        require(
            whole_multiple(self.delay, self.sample_period) and round(steps) >= 1,
            "delay tau",
            f"a whole number (>= 1) of sample periods h = {self.sample_period} s "
            f"(e.g. {max(1, round(steps)) * self.sample_period:.6g} s)",
            self.delay,
            "delay",
        )

    @property
    def delay_steps(self) -> int:
        """N = tau / h."""
        return int(round(self.delay / self.sample_period))
