"""The cable-angle observer's design parameters (``systems.cable_observer``: a Kalman filter on
the linearised pendulum on a moving tip). What the sensors are (their noise, lag and rates) is
the sensors' own (``params.Sensors``); this holds what the filter assumes of the motion it
does not measure well: the ship's roll, and how far the linear model is from the plant.

The roll is a wave filter: a damped harmonic oscillator driven by white noise,

    alpha'' + 2 zeta w_r alpha' + w_r^2 alpha = n_a,   E[n_a(t) n_a(s)] = q_a delta(t - s),

the linear wave-response model of ship motion estimation (Fossen, *Handbook of Marine Craft
Hydrodynamics and Motion Control*, 2011, section 11.2.3: a second-order wave-frequency model
at the peak frequency, relative damping 0.05-0.2). Its intensity follows from the roll's RMS
sigma: q_a = 4 zeta w_r^3 sigma^2 (the oscillator's stationary variance is q_a / (4 zeta
w_r^3)).

The cargo's and the boom's accelerations carry white "model error" of intensity
``cargo_accel_psd`` and ``boom_accel_psd``: the linear pendulum neglects the heave's
parametric term, the cargo's damping and sin(theta) - theta; the boom's motion is not modelled
(the filter follows it from its encoder as a random walk in rate).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from cranedrake.params._checks import finite as _finite
from cranedrake.params._checks import require


@dataclass(frozen=True)
class CableObserver:
    """A cable-angle observer (module docstring). rad, s, m.

    roll_frequency: w_r [rad/s] of the wave filter: the roll's dominant frequency (the
        platform's commanded frequency; at sea the roll's natural or the sea's peak).
    roll_rms: sigma [rad], the roll's RMS.
    roll_damping: zeta of the wave filter (ASSUMPTION: 0.1, in Fossen's range 0.05-0.2).
    cargo_accel_psd: q_c [m^2/s^3], white acceleration error of the cargo's horizontal motion.
    boom_accel_psd: q_b [rad^2/s^3], white acceleration of the boom (its random walk in rate).

    The two model-error intensities are the filter's tuning; ``SCALE_OBSERVER``'s are chosen
    on the calibrated scale model (``figures.controllers``' scale case, where they are said).
    """

    roll_frequency: float
    roll_rms: float
    roll_damping: float = 0.1
    cargo_accel_psd: float = 1e-3
    boom_accel_psd: float = 1.0

    def __post_init__(self):
        require(
            _finite(self.roll_frequency) and 0.01 <= self.roll_frequency <= 100.0,
            "observer.roll_frequency",
            "in [0.01, 100] rad/s",
            self.roll_frequency,
            "roll_frequency",
        )
        require(
            _finite(self.roll_rms) and 0.0 < self.roll_rms <= math.radians(45.0),
            "observer.roll_rms",
            "in (0, 45 deg] (rad)",
            self.roll_rms,
            "roll_rms",
        )
        require(
            _finite(self.roll_damping) and 0.0 < self.roll_damping <= 1.0,
            "observer.roll_damping",
            "in (0, 1]",
            self.roll_damping,
            "roll_damping",
        )
        for name, unit in (("cargo_accel_psd", "m^2/s^3"), ("boom_accel_psd", "rad^2/s^3")):
            value = getattr(self, name)
            require(
                _finite(value) and 0.0 < value <= 1e6,
                f"observer.{name}",
                f"in (0, 1e6] {unit}",
                value,
                name,
            )

    @property
    def roll_intensity(self) -> float:
        """q_a = 4 zeta w_r^3 sigma^2 (module docstring)."""
        return 4.0 * self.roll_damping * self.roll_frequency**3 * self.roll_rms**2
