"""The scale-model experiment (sections 6.2-6.4, ch 7): its sensors and the boom's servo."""

from __future__ import annotations

import math
from dataclasses import dataclass

from cranedrake.params._checks import finite as _finite
from cranedrake.params._checks import require
from cranedrake.params.crane import PidGains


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
    tilt_lag: the tilt sensor's internal filtering, a first-order lag [s] before its readings
        (None: none). Inclinometers filter their pendulum or MEMS signal; the thesis gives no
        figure, so the default is none and a study varies it.
    tilt_noise: the tilt sensor's measurement noise, Gaussian, standard deviation [rad] per
        reading (None: none); ``noise_seed`` seeds it (the same seed, the same run).
    breakaway: None keeps the smoothed Coulomb friction (``BoomMotorFriction``); a value
        >= ``friction`` [N m] makes it stick and slip (``StickSlipFriction``: Karnopp, stuck
        below ``breakaway``, sliding at ``friction``).
    command_hold: the computer writes the PID's command to its analog output once a loop and
        it is held (a zero-order hold at ``control_period``); False: continuous.
    """

    tilt_sample_rate: float | None = 20.0
    encoder_resolution: float | None = 2 * math.pi / 4000
    friction: float = 2.0
    control_period: float = 0.005
    tilt_lag: float | None = None
    tilt_noise: float | None = None
    noise_seed: int = 0
    breakaway: float | None = None
    command_hold: bool = False

    def __post_init__(self):
        if self.tilt_sample_rate is not None:
            require(
                _finite(self.tilt_sample_rate) and 0 < self.tilt_sample_rate <= 1e4,
                "tilt_sample_rate",
                "> 0 samples/s and at most 10 kHz (a tilt sensor's "
                "output), or None for an ideal sensor",
                self.tilt_sample_rate,
            )
        if self.encoder_resolution is not None:
            require(
                _finite(self.encoder_resolution) and 0 < self.encoder_resolution <= math.pi / 2,
                "encoder_resolution",
                "in (0, pi/2] rad (at least 4 counts per revolution), or None for ideal encoders",
                self.encoder_resolution,
            )
        require(
            _finite(self.friction) and self.friction >= 0, "friction", ">= 0 N m", self.friction
        )
        require(
            _finite(self.control_period) and 1e-4 <= self.control_period <= 1.0,
            "control_period",
            "> 0 s, in [1e-4, 1] s (a computer's loop)",
            self.control_period,
        )
        if self.tilt_lag is not None:
            require(
                _finite(self.tilt_lag) and 0 < self.tilt_lag <= 10.0,
                "tilt_lag",
                "in (0, 10] s, or None for no filtering",
                self.tilt_lag,
            )
        if self.tilt_noise is not None:
            require(
                _finite(self.tilt_noise) and 0 < self.tilt_noise <= 0.1,
                "tilt_noise",
                "in (0, 0.1] rad, or None for no noise",
                self.tilt_noise,
            )
        require(
            isinstance(self.noise_seed, int) and self.noise_seed >= 0,
            "noise_seed",
            "a whole number >= 0",
            self.noise_seed,
        )
        require(
            isinstance(self.command_hold, bool), "command_hold", "true or false", self.command_hold
        )
        if self.breakaway is not None:
            require(
                _finite(self.breakaway) and self.breakaway >= self.friction,
                "breakaway",
                f">= the sliding friction {self.friction:g} N m, or None for the smoothed "
                "Coulomb model",
                self.breakaway,
            )

    @classmethod
    def ideal(cls, control_period: float = 0.005) -> Sensors:
        return cls(
            tilt_sample_rate=None,
            encoder_resolution=None,
            friction=0.0,
            control_period=control_period,
            tilt_lag=None,
            tilt_noise=None,
            breakaway=None,
        )


@dataclass(frozen=True)
class BoomServo:
    """The scale model's boom drive: a brushless DC servo with its amplifier, winding a cable
    that runs over pulleys to the boom tip (section 6.2).

    torque_per_volt: boom torque per volt of command [N m/V] = K_a K_t n L / r.
    ASSUMPTION (the thesis gives none of these): current amplifier K_a = 1 A/V, torque constant
    K_t = 0.05 N m/A, drum radius r = 1 cm, a 2:1 purchase n = 2, and the cable pulling near
    the boom's tip, L = 0.4 m of moment arm: 4 N m/V at the boom.
    bandwidth_hz: the amplifier's and motor's torque loop, a first-order lag [Hz] (None:
        ideal). A brushless servo amplifier's current loop closes at 0.1-2 kHz; with the
        cable's stretch and the pulleys the torque at the boom is slower (ASSUMPTION).
    max_torque: the largest torque the drive gives at the boom [N m] (None: no limit), the
        amplifier's peak current through K_t n L / r.
    pull_only: the cable can only pull (raise the boom); the boom's weight keeps it taut, so
        the torque is clipped at 0 from below.
    reflected_inertia: the motor's rotor inertia seen at the boom, J_m (n L / r)^2 [kg m^2],
        added to the boom's (its coupling to the deck's roll, O(r / (n L)) of it, is left
        out). A small brushless motor's rotor, 1e-5 kg m^2 through the 80:1 drive, is
        0.064 kg m^2, a tenth of the scale boom's 0.66 kg m^2 (ASSUMPTION).
    """

    torque_per_volt: float = 1.0 * 0.05 * 2.0 * 0.4 / 0.01
    bandwidth_hz: float | None = None
    max_torque: float | None = None
    pull_only: bool = False
    reflected_inertia: float = 0.0

    def __post_init__(self):
        require(
            _finite(self.torque_per_volt) and self.torque_per_volt > 0,
            "torque_per_volt",
            "> 0 N m/V",
            self.torque_per_volt,
        )
        if self.bandwidth_hz is not None:
            require(
                _finite(self.bandwidth_hz) and 0.1 <= self.bandwidth_hz <= 1e4,
                "bandwidth_hz",
                "in [0.1, 1e4] Hz, or None for an ideal drive",
                self.bandwidth_hz,
            )
        if self.max_torque is not None:
            require(
                _finite(self.max_torque) and self.max_torque > 0,
                "max_torque",
                "> 0 N m, or None for no limit",
                self.max_torque,
            )
        require(isinstance(self.pull_only, bool), "pull_only", "true or false", self.pull_only)
        require(
            _finite(self.reflected_inertia) and self.reflected_inertia >= 0,
            "reflected_inertia",
            ">= 0 kg m^2",
            self.reflected_inertia,
        )

    @property
    def time_constant(self) -> float | None:
        """The torque lag's time constant 1 / (2 pi bandwidth) [s] (None: ideal)."""
        return None if self.bandwidth_hz is None else 1.0 / (2 * math.pi * self.bandwidth_hz)

    @property
    def torque_range(self) -> tuple[float, float]:
        """(lowest, highest) torque at the boom [N m]: 0 from below if the cable only pulls,
        +-``max_torque`` (or unbounded) otherwise."""
        top = math.inf if self.max_torque is None else self.max_torque
        return (0.0 if self.pull_only else -top), top

    def in_volts(self, gains: PidGains) -> PidGains:
        """A boom PID's torque gains as gains on the command in volts (divided by
        ``torque_per_volt``)."""
        g = self.torque_per_volt
        return PidGains(gains.kp / g, gains.ki / g, gains.kd / g)


SCALE_SERVO = BoomServo()
