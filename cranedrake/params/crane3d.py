"""The slewing crane: the planar crane's boom and cargo, plus the slewing house, the slew servo,
the actuator limits and the out-of-plane (slew) feedback law. SI throughout.

The thesis gives none of these (its crane never slews, its boom drive is unlimited): every value
in the presets is an ASSUMPTION, stated where it is set (``crane3d_presets``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

from cranedrake.params._checks import finite as _finite
from cranedrake.params._checks import require
from cranedrake.params.crane import Crane, DelayedFeedback, PidGains
from cranedrake.params.presets import MAX_POLE_OVER_OMEGA0, SCALE, scale_model, tacs1
from cranedrake.params.wind import CargoDrag


@dataclass(frozen=True)
class ActuatorLimits:
    """Rate and torque limits of the luff and slew drives (``math.inf``: no limit).

    luff_rate, slew_rate: the largest boom angular rate the drive can command [rad/s] (> 0).
    luff_torque, slew_torque: the largest torque magnitude about the luff / slew axis [N m]
        (> 0). The luff limit is on the torque the PID asks for, including the part that
        holds the boom's weight.
    """

    luff_rate: float = math.inf
    luff_torque: float = math.inf
    slew_rate: float = math.inf
    slew_torque: float = math.inf

    def __post_init__(self):
        for name in ("luff_rate", "luff_torque", "slew_rate", "slew_torque"):
            v = getattr(self, name)
            unit = "rad/s" if name.endswith("rate") else "N m"
            require(
                isinstance(v, (int, float)) and not math.isnan(v) and v > 0,
                f"actuator limit {name}",
                f"> 0 {unit} (inf for no limit)",
                v,
                name,
            )


@dataclass(frozen=True)
class Slew:
    """The slewing house and its servo.

    house_inertia: I_s, the house's (machinery, counterweight) moment of inertia about the slew
        axis [kg m^2] (>= 0); the house is symmetric about the axis, so only I_s enters.
    boom_axial_inertia: I_a, the boom's moment of inertia about its own long axis [kg m^2]
        (>= 0; 0 for a slender boom, the planar model's assumption).
    pid: the slew servo's PID gains, torque about the slew axis from sigma's error.
    """

    house_inertia: float
    pid: PidGains
    boom_axial_inertia: float = 0.0

    def __post_init__(self):
        require(
            _finite(self.house_inertia) and self.house_inertia >= 0,
            "house_inertia",
            ">= 0 kg m^2",
            self.house_inertia,
        )
        require(
            _finite(self.boom_axial_inertia) and self.boom_axial_inertia >= 0,
            "boom_axial_inertia",
            ">= 0 kg m^2",
            self.boom_axial_inertia,
        )
        require(isinstance(self.pid, PidGains), "slew pid", "a PidGains", self.pid, "pid")


class Crane3dNumbers(NamedTuple):
    """The 3-D crane's parameters as plain floats for its physics functions
    (``systems.crane3d_plant``), which also run compiled (``cranedrake.lanes.planar``): pivot
    distance
    d and angle phi, boom length L, boom mass m_b, its inertias about its middle across (i_c)
    and along (i_a) it, the house's about the slew axis (i_s), cargo mass m, damping mu and
    gravity g (SI), and the cargo's air drag k = rho C_D A / 2 along the swing plane's radial, its
    normal and the vertical [kg/m] (``params.wind.CargoDrag``). ``Crane3d.numbers``."""

    d: float
    phi: float
    L: float
    m_b: float
    i_c: float
    i_a: float
    i_s: float
    m: float
    mu: float
    g: float
    k_r: float
    k_t: float
    k_v: float


@dataclass(frozen=True)
class Crane3d:
    """A slewing, luffing crane with a spherical cargo pendulum (``systems.Crane3dPlant``).

    crane: the planar crane (boom, cargo, luff PID); its boom's nominal luff angle is the
        operator's starting luff angle.
    slew: the house and the slew servo.
    limits: the drives' rate and torque limits.
    slew_angle: sigma_0, the boom's starting slew from outboard [rad] (in (-pi, pi]).
    drag: the cargo's air drag (``params.wind.CargoDrag``; the default none, the thesis's
        cargo: a wind then moves nothing).
    """

    crane: Crane
    slew: Slew
    limits: ActuatorLimits = ActuatorLimits()
    slew_angle: float = 0.0
    drag: CargoDrag = CargoDrag()

    def __post_init__(self):
        require(isinstance(self.crane, Crane), "crane", "a params.Crane", self.crane, "crane")
        require(
            _finite(self.slew_angle) and -math.pi < self.slew_angle <= math.pi,
            "slew_angle",
            "in (-pi, pi] rad",
            self.slew_angle,
        )
        require(isinstance(self.drag, CargoDrag), "drag", "a params.wind.CargoDrag", self.drag)

    @property
    def numbers(self) -> Crane3dNumbers:
        """The parameters the physics functions take (``Crane3dNumbers``)."""
        b, c = self.crane.boom, self.crane.cargo
        return Crane3dNumbers(
            b.pivot_distance,
            b.pivot_angle,
            b.length,
            b.mass,
            b.inertia,
            self.slew.boom_axial_inertia,
            self.slew.house_inertia,
            c.mass,
            c.damping,
            c.gravity,
            *self.drag.coefficients,
        )

    @property
    def boom(self):
        return self.crane.boom

    @property
    def cargo(self):
        return self.crane.cargo


@dataclass(frozen=True)
class SwingFeedback:
    """The delayed-feedback laws on both planes: ``luff`` (eq 5.4, in-plane, theta) and
    ``slew`` (its out-of-plane twin on the tip's tangential position, phi_c), each a
    ``DelayedFeedback`` (gain, delay, sample period) or None (that plane uncontrolled).

    Both delay lines sample at one period (one controller computer), so the sample periods
    must agree. ``saturation_aware``: at a drive's rate limit the cancellation gives way to
    the feedback (``systems.rate_limiter``). ``scale_delay_with_period``: when the hoist
    changes the cable length, scale both delays with the pendulum's period, tau(t) = tau
    sqrt(l(t) / l_0) (the delay is tuned as a fraction of the period, Fig 5.3); the delay
    lines are sized for the longest delay.
    """

    luff: DelayedFeedback | None
    slew: DelayedFeedback | None = None
    scale_delay_with_period: bool = True
    # at a drive's rate limit the cancellation of the ship's motion gives way to the feedback
    # that damps the swing (``systems.rate_limiter``); False: one limiter on the whole law
    saturation_aware: bool = False

    def __post_init__(self):
        for name in ("luff", "slew"):
            law = getattr(self, name)
            require(
                law is None or isinstance(law, DelayedFeedback),
                f"{name} feedback",
                "a DelayedFeedback or None",
                law,
                name,
            )
        require(
            self.luff is not None or self.slew is not None,
            "feedback",
            "at least one of luff and slew (None means the uncontrolled crane)",
            None,
            "luff",
        )
        if self.luff is not None and self.slew is not None:
            require(
                (self.luff.cancellation, self.luff.cancel_translation)
                == (self.slew.cancellation, self.slew.cancel_translation),
                "slew cancellation",
                f"the luff law's (cancellation {self.luff.cancellation}, cancel_translation "
                f"{self.luff.cancel_translation}): one law places the tip in both planes",
                (self.slew.cancellation, self.slew.cancel_translation),
                "slew",
            )
            require(
                self.luff.sample_period == self.slew.sample_period,
                "slew sample_period",
                f"equal to the luff law's, {self.luff.sample_period} s (one controller "
                "computer samples both angles)",
                self.slew.sample_period,
                "slew",
            )

    @property
    def sample_period(self) -> float:
        return (self.luff or self.slew).sample_period

    @property
    def cancellation(self) -> float:
        """The laws' cancellation weight w (``DelayedFeedback.cancellation``; one for both)."""
        return (self.luff or self.slew).cancellation

    @property
    def cancel_translation(self) -> bool:
        """Whether the laws cancel the ship's measured translation (one for both)."""
        return (self.luff or self.slew).cancel_translation


# ---------------------------------------------------------------------------------------
# Presets: the T-ACS crane and the scale model, slewing
# ---------------------------------------------------------------------------------------

#: ASSUMPTION: the slewing house's inertia about the slew axis. Not in the thesis: a 30 LT
#: pedestal crane's house (machinery and counterweight, ~40 t at ~3 m) gives about 4e5 kg m^2,
#: a tenth of the boom's about the same axis.
TACS_HOUSE_INERTIA = 4.0e5
#: ASSUMPTION: the slew servo, a PD with both poles at 10 w0 (``PidGains.double_pole_pd``): a
#: slewing drive holds its house like a stiff spring and damper (a hydraulic motor behind
#: brake valves). A PID holding the slew, as the luff's, feeds the out-of-plane swing through
#: its integral term (+0.008 1/s at 5 w0, linearized); the PD at 10 w0 damps it at 0.0025 1/s
#: instead, and leaves a static error of 0.005 rad at the 5 deg rating heel.
SLEW_POLE_OVER_OMEGA0 = 10.0
#: ASSUMPTION: drive rates. Ship cranes of this class slew at about 1 rpm and luff from minimum
#: to maximum radius in 20-40 s: 0.10 rad/s slewing, 0.05 rad/s luffing.
TACS_SLEW_RATE = 0.10
TACS_LUFF_RATE = 0.05
#: ASSUMPTION: the luff drive's torque, 1.5 times the static moment of boom and cargo at the
#: nominal luff angle (margin to accelerate the boom); the slew drive's, the torque that holds
#: boom and cargo slewed across a 5 deg heel (the heel at which ship cranes are usually rated)
#: plus the torque that accelerates the slewing inertia at 0.2 rad/s^2. A weaker slew drive
#: lets a swinging cargo drag the boom past its rate limit (the limit is on the command).
LUFF_TORQUE_OVER_STATIC = 1.5
SLEW_RATING_HEEL = math.radians(5.0)
SLEW_RATING_ACCELERATION = 0.2


def static_luff_moment(crane: Crane) -> float:
    """The moment of boom and cargo about the luff pivot on a level, still ship at the nominal
    luff angle, the cargo hanging at rest: (m_b L/2 + m L) g cos beta_0 [N m]."""
    b, c = crane.boom, crane.cargo
    return (b.mass * b.length / 2 + c.mass * b.length) * c.gravity * math.cos(b.luff_angle)


def slew_inertia(crane: Crane, house_inertia: float, boom_axial_inertia: float = 0.0) -> float:
    """The inertia the slew torque sees at the nominal luff angle with the cargo hanging free
    [kg m^2]: I_s + m_b (rho/2)^2 + I_c cos^2 beta_0 + I_a sin^2 beta_0, rho = L cos beta_0.
    The cargo adds nothing: a pendulum does not follow a quick sideways move of its suspension
    (the Schur complement of the plant's mass matrix, ``systems.crane3d_plant``; tested)."""
    b = crane.boom
    rho, cb, sb = b.length * math.cos(b.luff_angle), math.cos(b.luff_angle), math.sin(b.luff_angle)
    return house_inertia + b.mass * (rho / 2) ** 2 + b.inertia * cb**2 + boom_axial_inertia * sb**2


def slewing(
    crane: Crane,
    house_inertia: float,
    slew_angle: float = 0.0,
    pole_over_omega0: float = SLEW_POLE_OVER_OMEGA0,
    limits: ActuatorLimits | None = None,
    boom_axial_inertia: float = 0.0,
) -> Crane3d:
    """A ``Crane3d`` from a planar crane: the slew servo a PD with both poles at
    -pole_over_omega0 w0 on ``slew_inertia`` (``PidGains.double_pole_pd``), and by default the
    limits of the rules above (rates of the T-ACS preset, torques from the crane's own
    moments)."""
    require(
        _finite(pole_over_omega0) and 0 < pole_over_omega0 <= MAX_POLE_OVER_OMEGA0,
        "slew pole_over_omega0",
        f"in (0, {MAX_POLE_OVER_OMEGA0:g}]",
        pole_over_omega0,
        "pole",
    )
    pole = pole_over_omega0 * crane.cargo.natural_frequency
    gains = PidGains.double_pole_pd(slew_inertia(crane, house_inertia, boom_axial_inertia), pole)
    if limits is None:
        b, c = crane.boom, crane.cargo
        rho = b.length * math.cos(b.luff_angle)
        limits = ActuatorLimits(
            luff_rate=TACS_LUFF_RATE,
            slew_rate=TACS_SLEW_RATE,
            luff_torque=LUFF_TORQUE_OVER_STATIC * static_luff_moment(crane),
            slew_torque=(b.mass * rho / 2 + c.mass * rho) * c.gravity * math.sin(SLEW_RATING_HEEL)
            + slew_inertia(crane, house_inertia, boom_axial_inertia) * SLEW_RATING_ACCELERATION,
        )
    return Crane3d(crane, Slew(house_inertia, gains, boom_axial_inertia), limits, slew_angle)


def tacs1_3d(slew_angle: float = 0.0, limits: ActuatorLimits | None = None, **kwargs) -> Crane3d:
    """The T-ACS crane (``presets.tacs1(**kwargs)``) slewing, with the house and limits above."""
    return slewing(tacs1(**kwargs), TACS_HOUSE_INERTIA, slew_angle, limits=limits)


def scale_model_3d(
    slew_angle: float = 0.0, limits: ActuatorLimits | None = None, **kwargs
) -> Crane3d:
    """The scale model slewing: the house inertia scaled by SCALE^5 (mass ~ SCALE^3, lengths
    ~ SCALE), the rates by sqrt(SCALE) (Froude scaling, times ~ sqrt(SCALE))."""
    crane = scale_model(**kwargs)
    if limits is None:
        probe = slewing(crane, TACS_HOUSE_INERTIA / SCALE**5)
        limits = ActuatorLimits(
            TACS_LUFF_RATE * math.sqrt(SCALE),
            probe.limits.luff_torque,
            TACS_SLEW_RATE * math.sqrt(SCALE),
            probe.limits.slew_torque,
        )
    return slewing(crane, TACS_HOUSE_INERTIA / SCALE**5, slew_angle, limits=limits)
