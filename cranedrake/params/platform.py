"""The ship-motion platform (chapters 2-4): the Carpal wrist, the Baldor motors, one axis's
drive and PD gains."""

from __future__ import annotations

from dataclasses import dataclass

from cranedrake.params._checks import finite as _finite
from cranedrake.params._checks import require
from cranedrake.units import deg, inch


@dataclass(frozen=True)
class CarpalWrist:
    """Carpal-wrist geometry (section 2.2): leg length, base-to-leg ratio R_b, home plunge
    ratio R_d (plunge distance / leg length at the home pose)."""

    leg_length: float
    base_ratio: float
    home_plunge_ratio: float

    def __post_init__(self):
        require(
            _finite(self.leg_length) and self.leg_length > 0, "leg_length", "> 0 m", self.leg_length
        )
        require(
            _finite(self.base_ratio) and 0 < self.base_ratio < 1,
            "base_ratio (R_b)",
            "in (0, 1)",
            self.base_ratio,
        )
        require(
            _finite(self.home_plunge_ratio) and 0 < self.home_plunge_ratio < 1,
            "home_plunge_ratio (R_d)",
            "in (0, 1)",
            self.home_plunge_ratio,
        )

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
        require(
            _finite(self.inductance) and self.inductance >= 0,
            "motor inductance",
            ">= 0 H",
            self.inductance,
        )


#: Baldor MEB-3363 with the gearbox's inertia (section 4.2).
BALDOR = DcMotor(
    resistance=1.2,
    torque_constant=0.381,
    back_emf_constant=0.381,
    inductance=4.6e-3,
    inertia=16.43e-4,
)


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
            require(
                _finite(self.encoder_resolution) and self.encoder_resolution > 0,
                "encoder_resolution",
                "> 0 rad, or None",
                self.encoder_resolution,
            )
        require(
            _finite(self.backlash) and self.backlash >= 0, "backlash", ">= 0 rad", self.backlash
        )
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
