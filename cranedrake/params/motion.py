"""Regular-sea ship motion: sinusoidal roll, pitch, heave and sway."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from cranedrake.params._checks import finite as _finite
from cranedrake.params._checks import require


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
        require(
            _finite(self.frequency_hz) and 0 <= self.frequency_hz <= self.MAX_FREQUENCY_HZ,
            "frequency_hz",
            f"in [0, {self.MAX_FREQUENCY_HZ:g}] Hz",
            self.frequency_hz,
        )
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
    #: A heave or sway accelerating at more than g (A w^2 > g) would throw the ship out of the
    #: water, and the cargo's cable would go slack (the model's rigid cable needs tension).
    MAX_ACCELERATION = 9.81
    #: ASSUMPTION: angular accelerations up to 10 rad/s^2 cover ship roll (~0.1 rad/s^2) and
    #: the platform's fastest motion (5 deg at 1 Hz, section 2.4: 3.4 rad/s^2), Froude-scaled
    #: ship motion at 1/24 included.
    MAX_ANGULAR_ACCELERATION = 10.0

    def __post_init__(self):
        for name in ("roll", "pitch"):
            h = getattr(self, name)
            require(
                abs(h.amplitude) < self.MAX_ANGLE,
                f"{name} amplitude",
                "below pi/4 rad (45 deg)",
                h.amplitude,
                f"{name}.amplitude",
            )
            require(
                abs(h.amplitude) * h.omega**2 <= self.MAX_ANGULAR_ACCELERATION,
                f"{name} amplitude",
                f"at most {self.MAX_ANGULAR_ACCELERATION:g} rad/s^2 of "
                f"angular acceleration A (2 pi f)^2 at {h.frequency_hz:g} Hz (here "
                f"{abs(h.amplitude) * h.omega**2:.4g} rad/s^2)",
                h.amplitude,
                f"{name}.amplitude",
            )
        for name in ("heave", "sway"):
            h = getattr(self, name)
            require(
                abs(h.amplitude) < self.MAX_TRANSLATION,
                f"{name} amplitude",
                f"below {self.MAX_TRANSLATION:g} m",
                h.amplitude,
                f"{name}.amplitude",
            )
            require(
                abs(h.amplitude) * h.omega**2 < self.MAX_ACCELERATION,
                f"{name} amplitude",
                f"such that the acceleration A (2 pi f)^2 stays below g = 9.81 m/s^2 at "
                f"{h.frequency_hz:g} Hz (here {abs(h.amplitude) * h.omega**2:.4g} m/s^2)",
                h.amplitude,
                f"{name}.amplitude",
            )
