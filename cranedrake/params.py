"""Parameters of the cranes, the ship motion and the controllers, with the thesis presets.

All values are SI. Each preset converts the thesis value once, with the thesis value and
unit visible beside the conversion (``ft(121.0)``: the boom is 121 ft long, Table 6.1).

Geometry of the planar crane (thesis Fig 5.4). The ship rolls by ``alpha`` about its
centre of gravity CG, which heaves by ``h``; the inertial frame has its origin on the
vertical line through CG, x horizontal (positive outboard, over the side where the boom
reaches), y up. The boom pivot O sits at distance ``d`` from CG, on a line at angle
``phi`` above the deck; the boom makes the angle ``beta`` with the deck, so that (eq 5.12)

    x_p = d cos(phi + alpha) + L cos(beta + alpha).

Values the thesis leaves open are parameters with documented default assumptions; they
are marked ``ASSUMPTION`` below.
"""

from __future__ import annotations

import math
import reprlib
from dataclasses import dataclass, field

from .units import THESIS_GRAVITY, deg, ft, inch, lb

_REPR = reprlib.Repr()
_REPR.maxlevel, _REPR.maxstring, _REPR.maxother = 2, 40, 40


def excerpt(value) -> str:
    """A short repr of ``value`` for messages: nested or long values are cut (``reprlib``),
    so a hostile value (a YAML alias bomb) is never expanded into a message."""
    return _REPR.repr(value)


class ParameterError(ValueError):
    """A parameter out of its allowed range. ``field`` is the dataclass field (dotted for a
    nested one, e.g. ``roll.amplitude``) so that a caller, such as the scenario loader, can
    name its own key for it."""

    def __init__(self, name: str, allowed: str, value, field: str | None = None):
        super().__init__(f"{name} must be {allowed}; got {excerpt(value)}")
        self.field = field if field is not None else name


def require(condition: bool, name: str, allowed: str, value, field: str | None = None) -> None:
    """Raise ``ParameterError`` naming the parameter, its allowed range and the value given;
    ``field`` is the dataclass field it concerns (default: ``name``)."""
    if not condition:
        raise ParameterError(name, allowed, value, field)


def _finite(x) -> bool:
    try:
        return math.isfinite(float(x))
    except (TypeError, ValueError):
        return False


@dataclass(frozen=True)
class Cargo:
    """The hoisted load as a planar pendulum (thesis section 5.1, Fig 5.1).

    cable_length: l, boom tip to the load's centre of gravity [m] (> 0).
    damping: mu [1/s], with 2 mu = C_D / m, the linear drag of eq 5.2 (>= 0).
    mass: m [kg] (> 0). Only the coupled boom-cargo plant needs it.
    gravity: g [m/s^2] (> 0). The presets use the thesis's 32.2 ft/s^2.
    """

    cable_length: float
    damping: float
    mass: float
    gravity: float = THESIS_GRAVITY

    def __post_init__(self):
        require(_finite(self.cable_length) and self.cable_length > 0, "cable_length",
                "a finite length > 0 m", self.cable_length)
        require(_finite(self.damping) and self.damping >= 0, "damping (mu)",
                "finite and >= 0 1/s", self.damping, "damping")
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
        require(_finite(self.pivot_distance) and self.pivot_distance > 0, "pivot_distance (d)",
                "> 0 m", self.pivot_distance)
        require(_finite(self.pivot_angle) and abs(self.pivot_angle) < math.pi, "pivot_angle (phi)",
                "in (-pi, pi) rad", self.pivot_angle)
        require(_finite(self.length) and self.length > 0, "boom length (L)", "> 0 m", self.length)
        require(_finite(self.luff_angle) and 0 < self.luff_angle < math.pi / 2, "luff_angle (beta_0)",
                "in (0, pi/2) rad", self.luff_angle, "luff_angle")
        require(_finite(self.mass) and self.mass > 0, "boom mass", "> 0 kg", self.mass, "mass")
        if self.inertia is None:
            object.__setattr__(self, "inertia", self.mass * self.length**2 / 12.0)
        require(_finite(self.inertia) and self.inertia > 0, "boom inertia", "> 0 kg m^2",
                self.inertia)

    @classmethod
    def from_offsets(cls, outboard: float, height: float, **kwargs) -> "Boom":
        """Place the pivot by its outboard and vertical offsets from the ship's CG [m]."""
        return cls(pivot_distance=math.hypot(outboard, height),
                   pivot_angle=math.atan2(height, outboard), **kwargs)

    @property
    def inertia_about_pivot(self) -> float:
        """I_O = I_c + m_b (L/2)^2 [kg m^2]."""
        return self.inertia + self.mass * (self.length / 2) ** 2

    @property
    def nominal_tip_x(self) -> float:
        """x_0: the tip's inertial x at the nominal luff angle on a level ship (eq 5.12) [m]."""
        return (self.pivot_distance * math.cos(self.pivot_angle)
                + self.length * math.cos(self.luff_angle))


@dataclass(frozen=True)
class PidGains:
    """Gains of the boom PID, torque = kp e + ki int(e) + kd de/dt [N m/rad, N m/(rad s), N m s/rad]."""

    kp: float
    ki: float
    kd: float

    def __post_init__(self):
        for name in ("kp", "ki", "kd"):
            v = getattr(self, name)
            require(_finite(v) and v >= 0, f"boom PID gain {name}", "finite and >= 0", v)

    @classmethod
    def triple_pole(cls, inertia: float, pole: float) -> "PidGains":
        """Place all three closed-loop poles of I s^3 + kd s^2 + kp s + ki at s = -pole.

        For a pure inertia I driven by the PID with the reference rate fed to the derivative
        term, the error transfer function is s^3 / (s + pole)^3: at the pendulum frequency
        w0 = pole / 5 the boom lags its reference by under 1 %.
        """
        require(_finite(inertia) and inertia > 0, "inertia", "> 0 kg m^2", inertia)
        require(_finite(pole) and pole > 0, "pole", "> 0 rad/s", pole)
        return cls(kp=3 * inertia * pole**2, ki=inertia * pole**3, kd=3 * inertia * pole)


@dataclass(frozen=True)
class Crane:
    """A ship-mounted crane: boom, cargo and the boom's PID."""

    boom: Boom
    cargo: Cargo
    pid: PidGains

    @property
    def effective_boom_inertia(self) -> float:
        """Inertia the luff torque sees at the nominal pose, cargo hanging free [kg m^2].

        The Schur complement of the boom-cargo mass matrix at theta = 0:
        I_O + m L^2 cos^2(beta_0) (the cargo follows the tip vertically, not sideways).
        """
        b = self.boom
        return b.inertia_about_pivot + self.cargo.mass * (b.length * math.cos(b.luff_angle)) ** 2


@dataclass(frozen=True)
class Harmonic:
    """A sinusoid A sin(2 pi f t + phase): amplitude [rad or m], frequency [Hz], phase [rad]."""

    amplitude: float = 0.0
    frequency_hz: float = 0.0
    phase: float = 0.0

    #: Wave-induced ship motion lies below about 1 Hz; 10 Hz bounds anything a ship (or the
    #: platform, whose limit is about 1 Hz, section 2.4) can do.
    MAX_FREQUENCY_HZ = 10.0

    def __post_init__(self):
        require(_finite(self.amplitude), "amplitude", "finite", self.amplitude)
        require(_finite(self.frequency_hz) and 0 <= self.frequency_hz <= self.MAX_FREQUENCY_HZ,
                "frequency_hz", f"in [0, {self.MAX_FREQUENCY_HZ:g}] Hz", self.frequency_hz)
        require(_finite(self.phase), "phase", "finite", self.phase)

    @property
    def omega(self) -> float:
        return 2 * math.pi * self.frequency_hz


@dataclass(frozen=True)
class ShipMotion:
    """Sinusoidal roll [rad], pitch [rad], heave [m] and sway [m] of the ship (or platform).

    The planar crane uses roll, heave and sway (the boom reaches over the side, perpendicular
    to the ship's axis, thesis section 6.1; the thesis's ship does not sway); pitch is carried
    for the platform.
    """

    roll: Harmonic = field(default_factory=Harmonic)
    pitch: Harmonic = field(default_factory=Harmonic)
    heave: Harmonic = field(default_factory=Harmonic)
    sway: Harmonic = field(default_factory=Harmonic)

    #: A ship rolling or pitching 45 deg has capsized or is about to; translations of 50 m
    #: exceed any sea (the largest waves measured are about 30 m high).
    MAX_ANGLE = math.pi / 4
    MAX_TRANSLATION = 50.0

    def __post_init__(self):
        for name in ("roll", "pitch"):
            a = getattr(self, name).amplitude
            require(abs(a) < self.MAX_ANGLE, f"{name} amplitude", "below pi/4 rad (45 deg)", a,
                    f"{name}.amplitude")
        for name in ("heave", "sway"):
            a = getattr(self, name).amplitude
            require(abs(a) < self.MAX_TRANSLATION, f"{name} amplitude",
                    f"below {self.MAX_TRANSLATION:g} m", a, f"{name}.amplitude")


@dataclass(frozen=True)
class DelayedFeedback:
    """The time-delayed cable-angle feedback of eq 5.4: x_p = x_0 + k l sin(theta(t - tau)).

    gain: k, with |k| < 1 (for |k| >= 1 the neutral delay equation 5.6 has roots with
        Re s >= ln|k| / tau >= 0: it is not strongly stable).
    delay: tau [s] (> 0), a whole number of sample periods.
    sample_period: h [s] (> 0), the period at which the cable angle is sampled into the delay
        line. The sampled value is held for one period, so the feedback lags the continuous
        angle by tau to tau + h (tau + h/2 on average).
    """

    gain: float
    delay: float
    sample_period: float = 0.01

    def __post_init__(self):
        require(_finite(self.gain) and abs(self.gain) < 1, "gain k", "in (-1, 1)", self.gain,
                "gain")
        require(_finite(self.sample_period) and self.sample_period > 0, "sample_period h",
                "> 0 s", self.sample_period, "sample_period")
        require(_finite(self.delay) and self.delay > 0, "delay tau", "> 0 s", self.delay, "delay")
        steps = self.delay / self.sample_period
        require(abs(steps - round(steps)) < 1e-9 * max(1.0, steps) and round(steps) >= 1,
                "delay tau", f"a whole number (>= 1) of sample periods h = {self.sample_period} s "
                f"(e.g. {max(1, round(steps)) * self.sample_period:.6g} s)", self.delay, "delay")

    @property
    def delay_steps(self) -> int:
        """N = tau / h."""
        return int(round(self.delay / self.sample_period))


# ---------------------------------------------------------------------------------------
# Presets
# ---------------------------------------------------------------------------------------

#: Scale of the model crane, section 6.2 ("1/24.175 scale model of a T-ACS 1 crane").
SCALE = 24.175

# T-ACS 1, Table 6.1, crane 2. The CG is taken on the centreline, KG above the keel.
TACS_KG = ft(21.81)  # KG 21.81 ft
TACS_CRANE2_OUTBOARD = ft(27.17)  # crane 2: 27.17 ft starboard of the centreline
TACS_SLEW_RING_ABOVE_KEEL = ft(69.83)  # bottom of crane 2's slew ring: 69.83 ft above keel
TACS_BOOM_LENGTH = ft(121.0)  # boom length 121 ft
TACS_CABLE_LENGTH = ft(89.0)  # load CG 89 ft below the boom tip (section 6.1): 0.096 Hz
TACS_CARGO_MASS = lb(44_800.0)  # full-size cargo 44,800 lb (section 6.2)

#: ASSUMPTION: boom pivot (heel pin) height above the bottom of the slew ring. Not in the
#: thesis; pedestal cranes of this class carry the heel pin roughly 12 ft above the ring.
TACS_PIVOT_ABOVE_SLEW_RING = ft(12.0)
#: ASSUMPTION: nominal luff angle. 30 deg puts the tip 120 ft above the CG and 132 ft
#: outboard, and the load (89 ft below the tip) about 20 ft above the waterline, over a
#: lighter alongside: consistent with the scale drawing of Fig 6.1.
TACS_LUFF_ANGLE = deg(30.0)
#: ASSUMPTION: boom mass, a 121 ft lattice boom of a 30 LT crane, about 12 t.
TACS_BOOM_MASS = 12_000.0
#: ASSUMPTION: closed-loop pole of the boom PID, as a multiple of the pendulum's w0.
BOOM_POLE_OVER_OMEGA0 = 5.0


def design_crane(boom: Boom, cargo: Cargo, pole_over_omega0: float = BOOM_POLE_OVER_OMEGA0) -> Crane:
    """A crane whose boom PID puts its three poles at -pole_over_omega0 w0 (``PidGains.triple_pole``)."""
    probe = Crane(boom, cargo, PidGains(0.0, 0.0, 0.0))
    gains = PidGains.triple_pole(probe.effective_boom_inertia,
                                 pole_over_omega0 * cargo.natural_frequency)
    return Crane(boom, cargo, gains)


def tacs1(pole_over_omega0: float = BOOM_POLE_OVER_OMEGA0,
          pivot_above_slew_ring: float = TACS_PIVOT_ABOVE_SLEW_RING,
          luff_angle: float = TACS_LUFF_ANGLE, boom_mass: float = TACS_BOOM_MASS) -> Crane:
    """The T-ACS 1 crane 2 of Table 6.1 with an 89 ft hoist (section 6.1): no damping.

    The keyword arguments are the values the thesis leaves open (module constants marked
    ASSUMPTION); ``analysis/sensitivity_assumptions.py`` varies them.
    """
    pivot_height = TACS_SLEW_RING_ABOVE_KEEL - TACS_KG + pivot_above_slew_ring
    boom = Boom.from_offsets(TACS_CRANE2_OUTBOARD, pivot_height, length=TACS_BOOM_LENGTH,
                             luff_angle=luff_angle, mass=boom_mass)
    cargo = Cargo(cable_length=TACS_CABLE_LENGTH, damping=0.0, mass=TACS_CARGO_MASS)
    return design_crane(boom, cargo, pole_over_omega0)


def scale_model(pole_over_omega0: float = BOOM_POLE_OVER_OMEGA0,
                luff_angle: float = TACS_LUFF_ANGLE) -> Crane:
    """The 1/24.175 scale crane of section 6.2: 3.33 ft cable (0.495 Hz), mu = 0.01 1/s, 3.0 lb.

    Geometry is the T-ACS preset divided by the scale; the boom mass is scaled by SCALE^3
    (ASSUMPTION: the thesis gives neither the model's boom mass nor its inertia).
    """
    full = tacs1(pole_over_omega0, luff_angle=luff_angle)
    b = full.boom
    boom = Boom(pivot_distance=b.pivot_distance / SCALE, pivot_angle=b.pivot_angle,
                length=b.length / SCALE, luff_angle=b.luff_angle, mass=b.mass / SCALE**3)
    cargo = Cargo(cable_length=ft(3.33), damping=0.01, mass=lb(3.0))  # 3.33 ft, 0.01 1/s, 3.0 lb
    return design_crane(boom, cargo, pole_over_omega0)


def _check_detuning(detuning) -> None:
    require(_finite(detuning) and -0.9 < detuning < 10, "detuning",
            "in (-0.9, 10), e.g. 0.15 for +15 %", detuning)


def tacs1_resonant_motion(crane: Crane, detuning: float = 0.0) -> ShipMotion:
    """Roll 1 deg at the pendulum's natural frequency, heave 1 ft at twice it (section 6.3).

    ``detuning`` scales both frequencies by (1 + detuning); the thesis detunes by 15 %.
    """
    _check_detuning(detuning)
    f0 = crane.cargo.natural_frequency_hz * (1.0 + detuning)
    return ShipMotion(roll=Harmonic(deg(1.0), f0), heave=Harmonic(ft(1.0), 2 * f0))


def scale_model_resonant_motion(detuning: float = 0.0) -> ShipMotion:
    """Roll 1 deg at 0.5 Hz and heave 0.5 in at 1.0 Hz (sections 6.3, 6.4), optionally detuned."""
    _check_detuning(detuning)
    s = 1.0 + detuning
    return ShipMotion(roll=Harmonic(deg(1.0), 0.5 * s), heave=Harmonic(inch(0.5), 1.0 * s))


#: Fig 6.5: k = 0.05, tau = 2.5 s on the T-ACS.
TACS_CONTROL = DelayedFeedback(gain=0.05, delay=2.5, sample_period=0.01)
#: Figs 6.6, 6.7: k = 0.5, tau = 0.55 s on the scale model.
SCALE_CONTROL = DelayedFeedback(gain=0.5, delay=0.55, sample_period=0.005)

__all__ = [
    "Boom", "Cargo", "Crane", "design_crane", "DelayedFeedback", "excerpt", "Harmonic",
    "ParameterError", "PidGains", "ShipMotion", "SCALE", "SCALE_CONTROL", "TACS_CONTROL",
    "require", "scale_model",
    "scale_model_resonant_motion", "tacs1", "tacs1_resonant_motion",
]


# ---------------------------------------------------------------------------------------
# The ship-motion platform (chapters 2-4)
# ---------------------------------------------------------------------------------------

@dataclass(frozen=True)
class CarpalWrist:
    """Carpal-wrist geometry (section 2.2): leg length, base-to-leg ratio R_b, home plunge
    ratio R_d (plunge distance / leg length at the home pose)."""

    leg_length: float
    base_ratio: float
    home_plunge_ratio: float

    def __post_init__(self):
        require(_finite(self.leg_length) and self.leg_length > 0, "leg_length", "> 0 m",
                self.leg_length)
        require(_finite(self.base_ratio) and 0 < self.base_ratio < 1, "base_ratio (R_b)",
                "in (0, 1)", self.base_ratio)
        require(_finite(self.home_plunge_ratio) and 0 < self.home_plunge_ratio < 1,
                "home_plunge_ratio (R_d)", "in (0, 1)", self.home_plunge_ratio)

    @property
    def base_length(self) -> float:
        return self.base_ratio * self.leg_length

    @property
    def home_plunge(self) -> float:
        return self.home_plunge_ratio * self.leg_length


#: The ship-motion platform: R_b = 0.375, R_d = 0.875, base length 4.724 in, leg 12.598 in.
PLATFORM_WRIST = CarpalWrist(leg_length=inch(12.598), base_ratio=0.375, home_plunge_ratio=0.875)


@dataclass(frozen=True)
class DcMotor:
    """A DC servo motor with its load (section 4.2): R [ohm], K_m [N m/A], K_b [V s/rad],
    L [H] (the models here neglect it, as eq 4.13 does), I [kg m^2] at the motor shaft."""

    resistance: float
    torque_constant: float
    back_emf_constant: float
    inductance: float
    inertia: float

    def __post_init__(self):
        for name in ("resistance", "torque_constant", "back_emf_constant", "inertia"):
            v = getattr(self, name)
            require(_finite(v) and v > 0, f"motor {name}", "> 0", v)
        require(_finite(self.inductance) and self.inductance >= 0, "motor inductance", ">= 0 H",
                self.inductance)


#: Baldor MEB-3363 with the gearbox's inertia (section 4.2).
BALDOR = DcMotor(resistance=1.2, torque_constant=0.381, back_emf_constant=0.381,
                 inductance=4.6e-3, inertia=16.43e-4)


@dataclass(frozen=True)
class LegDrive:
    """One platform axis (Fig 4.2): PD on the motor angle (eq 4.6), amplifier, motor, 100:1
    gearhead, 1:1 parallel four-bar to the basal leg. kp [V/rad], kd [V s/rad]."""

    motor: DcMotor = BALDOR
    amplifier_gain: float = 9.0
    gear_ratio: float = 100.0
    linkage_ratio: float = 1.0
    kp: float = 1.95
    kd: float = 0.00244
    #: Optional non-idealities (section 2.4), off by default: the motor encoders' resolution
    #: [rad of motor shaft] (the thesis's 0.09 deg: ``PLATFORM_ENCODER``) and the gearheads'
    #: backlash [rad of leg] (0.17 deg: ``PLATFORM_BACKLASH``).
    encoder_resolution: float | None = None
    backlash: float = 0.0

    def __post_init__(self):
        if self.encoder_resolution is not None:
            require(_finite(self.encoder_resolution) and self.encoder_resolution > 0,
                    "encoder_resolution", "> 0 rad, or None", self.encoder_resolution)
        require(_finite(self.backlash) and self.backlash >= 0, "backlash", ">= 0 rad",
                self.backlash)
        for name in ("amplifier_gain", "gear_ratio", "linkage_ratio"):
            v = getattr(self, name)
            require(_finite(v) and v > 0, name, "> 0", v)
        require(_finite(self.kp) and self.kp >= 0, "kp", ">= 0", self.kp)
        require(_finite(self.kd) and self.kd >= 0, "kd", ">= 0", self.kd)

    @property
    def reduction(self) -> float:
        """Motor angle per leg angle."""
        return self.gear_ratio * self.linkage_ratio


PLATFORM_DRIVE = LegDrive()
PLATFORM_ENCODER = deg(0.09)  # 1000-line encoders, section 2.4
PLATFORM_BACKLASH = deg(0.17)  # Bayside PG-142-100 backlash, section 2.4


# ---------------------------------------------------------------------------------------
# The scale-model experiment (sections 6.2-6.4, ch 7)
# ---------------------------------------------------------------------------------------

@dataclass(frozen=True)
class Sensors:
    """The experiment's sensors and boom-motor friction; None (or 0) makes each ideal.

    tilt_sample_rate: the tilt sensor's samples per second (thesis: 20); the law then uses the
        sampled roll, its rate by backward difference, no acceleration.
    encoder_resolution: quantum of the boom-pivot and boom-tip encoders [rad]. ASSUMPTION:
        1000-line encoders read in quadrature, as on the platform's motors: 2 pi / 4000.
    friction: the boom motor's Coulomb friction, felt at the boom [N m]: the dead zone the
        thesis reports. ASSUMPTION: 2 N m, about 9 % of the torque that holds the boom up
        (the thesis calls it "significant").
    control_period: the computer's loop period [s], at which the encoders are read and the
        delay line is fed. ASSUMPTION: 5 ms.
    """

    tilt_sample_rate: float | None = 20.0
    encoder_resolution: float | None = 2 * math.pi / 4000
    friction: float = 2.0
    control_period: float = 0.005

    def __post_init__(self):
        if self.tilt_sample_rate is not None:
            require(_finite(self.tilt_sample_rate) and self.tilt_sample_rate > 0,
                    "tilt_sample_rate", "> 0 samples/s, or None for an ideal sensor",
                    self.tilt_sample_rate)
        if self.encoder_resolution is not None:
            require(_finite(self.encoder_resolution) and 0 < self.encoder_resolution <= math.pi / 2,
                    "encoder_resolution", "in (0, pi/2] rad (at least 4 counts per revolution), "
                    "or None for ideal encoders", self.encoder_resolution)
        require(_finite(self.friction) and self.friction >= 0, "friction", ">= 0 N m",
                self.friction)
        require(_finite(self.control_period) and self.control_period > 0, "control_period",
                "> 0 s", self.control_period)

    @classmethod
    def ideal(cls, control_period: float = 0.005) -> "Sensors":
        return cls(tilt_sample_rate=None, encoder_resolution=None, friction=0.0,
                   control_period=control_period)


@dataclass(frozen=True)
class BoomServo:
    """The scale model's boom drive: a brushless DC servo with its amplifier, winding a cable
    that runs over pulleys to the boom tip (section 6.2).

    torque_per_volt: boom torque per volt of command [N m/V] = K_a K_t n L / r.
    ASSUMPTION (the thesis gives none of these): current amplifier K_a = 1 A/V, torque constant
    K_t = 0.05 N m/A, drum radius r = 1 cm, a 2:1 purchase n = 2, and the cable pulling near
    the boom's tip, L = 0.4 m of moment arm: 4 N m/V at the boom.
    """

    torque_per_volt: float = 1.0 * 0.05 * 2.0 * 0.4 / 0.01

    def __post_init__(self):
        require(_finite(self.torque_per_volt) and self.torque_per_volt > 0, "torque_per_volt",
                "> 0 N m/V", self.torque_per_volt)


SCALE_SERVO = BoomServo()
