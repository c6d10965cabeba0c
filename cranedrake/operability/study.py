"""The operability study's definition: its controllers, criteria, gain-design settings, sea-state
grid and the ``OperabilityStudy`` that holds them (the overview is in
``cranedrake.operability``).
"""

from __future__ import annotations

import hashlib
import math
import pickle
from dataclasses import dataclass, field, replace

import numpy as np

from cranedrake.extremes import DEFAULT_EXPOSURE_S, DEFAULT_NON_EXCEEDANCE
from cranedrake.lanes import crane3d as lanes3d
from cranedrake.lanes import planar as lanes2d
from cranedrake.params import Crane, DelayedFeedback, ParameterError, require
from cranedrake.params._checks import whole_multiple
from cranedrake.params.crane3d import Crane3d
from cranedrake.params.mru import Mru, mru_numbers
from cranedrake.params.wind import Wind
from cranedrake.seas.rao import RaoTable, check_coverage
from cranedrake.seas.sea_tables import SeaStateTable
from cranedrake.seas.ship_motion import STARBOARD, MotionComponents, crane_motion
from cranedrake.seas.waves import SeaState
from cranedrake.seas.wind import WindComponents, wind_components
from cranedrake.systems.boom_cargo_plant import holding_torque

__all__ = [
    "SPECTRAL_POINTS",
    "KINDS",
    "STARTS",
    "SWING_STATISTICS",
    "Controller",
    "Criteria",
    "TORQUE_LIMIT_OVER_STATIC",
    "Design",
    "Grid",
    "hs_steps",
    "OperabilityStudy",
]

#: Frequency points of the stationary spectral estimates (the uncontrolled resonance with
#: mu = 1e-3 1/s converges to 1e-4 relative on them).
SPECTRAL_POINTS = 20_000
#: The controller kinds of a study.
KINDS = ("none", "delayed_feedback", "designed")
#: What a study's swing limits bound: the significant swing (2 sigma) or its extreme over the
#: exposure at the probability of non-exceedance (``cranedrake.extremes``).
SWING_STATISTICS = ("significant", "extreme")
#: How a study's runs start: on the stationary response to their sea (``lanes.stationary``)
#: or at rest, the cable hanging still.
STARTS = ("stationary", "rest")


@dataclass(frozen=True)
class Controller:
    """One controller of a study: ``none`` (the boom fixed on the deck), ``delayed_feedback``
    with its gain k and delay tau [s], or ``designed`` (``design_gains``). A
    ``delayed_feedback`` law cancels the ship's measured motion with the weight
    ``cancellation`` w and, with ``cancel_translation``, its horizontal translation too (the
    law in inertial coordinates, ``kinematics.feedback_boom_reference``; the study's MRU
    measures it); the designed controller's are the design's (``Design.cancellations``,
    ``Design.cancel_translation``)."""

    name: str
    kind: str
    gain: float | None = None
    delay: float | None = None
    slew_gain: float | None = None  # the 3-D crane's slew law k_s (None: the slew held)
    slew_delay: float | None = None
    cancellation: float = 1.0
    cancel_translation: bool = False
    # 3-D: at a drive's rate limit the cancellation gives way to the feedback
    # (``systems.rate_limiter``); the drive then never passes its limit, and the cell is
    # judged on what the swing does
    saturation_aware: bool = False

    def __post_init__(self):
        require(
            not (self.saturation_aware and self.kind == "none"),
            f"controller {self.name}: saturation_aware",
            "for a controller with a law (delayed_feedback or designed)",
            self.saturation_aware,
        )
        if self.kind != "delayed_feedback":
            require(
                self.cancellation == 1.0 and not self.cancel_translation,
                f"controller {self.name}: cancellation, cancel_translation",
                "for type delayed_feedback only (the designed controller's are the design's)",
                (self.cancellation, self.cancel_translation),
            )
        else:  # the law's own checks, with the controller's name
            require(
                math.isfinite(self.cancellation) and 0.0 <= self.cancellation <= 1.0,
                f"controller {self.name}: cancellation",
                "in [0, 1]",
                self.cancellation,
            )
        require(self.kind in KINDS, f"controller {self.name}: type", " | ".join(KINDS), self.kind)
        if self.kind == "delayed_feedback":
            require(
                self.gain is not None and self.delay is not None,
                f"controller {self.name}",
                "given a gain and a delay_s",
                (self.gain, self.delay),
            )
        require(
            (self.slew_gain is None) == (self.slew_delay is None),
            f"controller {self.name}",
            "given both slew_gain and slew_delay_s, or neither",
            (self.slew_gain, self.slew_delay),
        )


@dataclass(frozen=True)
class Criteria:
    """The limits a workable cell stays within (module docstring); None: not a criterion,
    except ``luff_torque``, whose None is ``TORQUE_LIMIT_OVER_STATIC`` times the boom's static
    moment (a drive always has a torque limit). Angles [rad], lengths [m], rates [rad/s],
    torques [N m]. ``max_swing``, ``max_excursion`` and the luff rate are judged on the
    largest value over ``exposure`` seconds not exceeded with probability ``non_exceedance``
    (``cranedrake.extremes.rayleigh_level``); the ``significant_swing`` limits bound the
    significant swing or, with ``swing_statistic: extreme``, that extreme of the swing."""

    significant_swing: tuple = (math.radians(2.0), math.radians(5.0))
    max_swing: float | None = None
    max_excursion: float | None = None
    # the crane tip's vertical motion [m] and velocity [m/s] and the cargo's horizontal
    # excursion (inertial, about its mean) [m], each judged on its extreme over the exposure
    max_tip_heave: float | None = None
    max_tip_velocity: float | None = None
    max_cargo_excursion: float | None = None
    luff_rate: float | None = None
    luff_torque: float | None = None
    no_strike: bool = True
    swing_statistic: str = "significant"  # what ``significant_swing``'s limits bound
    exposure: float = DEFAULT_EXPOSURE_S  # [s] the extremes' exposure (cranedrake.extremes)
    non_exceedance: float = DEFAULT_NON_EXCEEDANCE  # their probability of non-exceedance

    def __post_init__(self):
        object.__setattr__(self, "significant_swing", tuple(self.significant_swing))
        require(
            len(self.significant_swing) >= 1
            and all(math.isfinite(v) and 0 < v <= MAX_SWING_LIMIT for v in self.significant_swing)
            and list(self.significant_swing) == sorted(set(self.significant_swing)),
            "criteria.significant_swing",
            f"one or more increasing angles in (0, {math.degrees(MAX_SWING_LIMIT):g} deg] "
            "(a swing beyond is no cargo handling)",
            self.significant_swing,
        )
        require(
            self.swing_statistic in SWING_STATISTICS,
            "criteria.swing_statistic",
            " | ".join(SWING_STATISTICS),
            self.swing_statistic,
        )
        require(
            math.isfinite(self.exposure) and self.exposure > 0,
            "criteria.exposure_s",
            "> 0 [s]",
            self.exposure,
        )
        require(
            0 < self.non_exceedance < 1,
            "criteria.non_exceedance",
            "a probability in (0, 1)",
            self.non_exceedance,
        )
        for name, top, unit in (
            ("max_swing", math.radians(90.0), "rad (90 deg)"),
            ("max_excursion", 1000.0, "m"),
            ("max_tip_heave", 100.0, "m"),
            ("max_tip_velocity", 100.0, "m/s"),
            ("max_cargo_excursion", 1000.0, "m"),
            ("luff_rate", 10.0, "rad/s"),
            ("luff_torque", 1e12, "N m"),
        ):
            v = getattr(self, name)
            require(
                v is None or (math.isfinite(v) and 0 < v <= top),
                f"criteria.{name}",
                f"in (0, {top:g}] {unit} (or null: not a criterion)",
                v,
            )


#: The largest significant-swing limit a study judges by [rad]: 45 deg.
MAX_SWING_LIMIT = math.radians(45.0)
#: The crane's pedestal within this of the ship's centre of gravity [m]: the largest ships
#: are 460 m long and 70 m wide (a position beyond is a unit or sign mistake).
MAX_CRANE_OFFSET = (300.0, 100.0, 100.0)

#: ASSUMPTION (as the 3-D crane's, ``params.crane3d.ActuatorLimits``): the luff drive gives at
#: most 1.5 times the boom's static moment.
TORQUE_LIMIT_OVER_STATIC = 1.5


@dataclass(frozen=True)
class Design:
    """The gain design's search (module docstring): gains k, delays as fractions of the
    pendulum's period (rounded to whole sample periods), the least damping ratio of the
    rightmost root, and the frequency points of the candidates' spectral estimates (a loop
    damped at >= 5 % of critical converges to 1e-6 with 2000; the uncontrolled crane's sharp
    resonance is resolved on ``SPECTRAL_POINTS``)."""

    gains: tuple = tuple(np.round(np.linspace(0.02, 0.5, 25), 4))
    delay_fractions: tuple = tuple(np.round(np.linspace(0.05, 0.5, 19), 4))
    min_damping_ratio: float = 0.05
    points: int = 2000
    # the 3-D crane's candidates, each a linearised 3-D lane solved at every frequency: on the
    # default study 250 pick the same gains as 2000, their limits within 1e-4
    points_3d: int = 250
    # the cancellation weights w searched (the law in inertial coordinates,
    # ``kinematics.feedback_boom_reference``) and whether the designed law cancels the
    # ship's translation too: (1.0,) and False are the thesis's law
    cancellations: tuple = (1.0,)
    cancel_translation: bool = False

    def __post_init__(self):
        object.__setattr__(self, "gains", tuple(float(g) for g in self.gains))
        object.__setattr__(self, "cancellations", tuple(float(w) for w in self.cancellations))
        require(
            len(self.cancellations) >= 1
            and all(math.isfinite(w) and 0.0 <= w <= 1.0 for w in self.cancellations)
            and list(self.cancellations) == sorted(set(self.cancellations)),
            "design.cancellations",
            "one or more increasing weights w in [0, 1]",
            self.cancellations,
        )
        object.__setattr__(self, "delay_fractions", tuple(float(f) for f in self.delay_fractions))
        require(
            len(self.gains) >= 1 and all(0 < abs(g) < 1 for g in self.gains),
            "design.gains",
            "one or more gains with 0 < |k| < 1",
            self.gains,
        )
        require(
            len(self.delay_fractions) >= 1 and all(0 < f <= 2 for f in self.delay_fractions),
            "design.delay_fractions",
            "one or more tau / T in (0, 2]",
            self.delay_fractions,
        )
        require(
            0 <= self.min_damping_ratio < 1,
            "design.min_damping_ratio",
            "in [0, 1)",
            self.min_damping_ratio,
        )
        require(
            isinstance(self.points, int) and self.points >= 200,
            "design.points",
            "a whole number >= 200",
            self.points,
        )
        require(
            isinstance(self.points_3d, int) and self.points_3d >= 100,
            "design.points_3d",
            "a whole number >= 100",
            self.points_3d,
        )


def _sorted_grid(values, name: str, unit: str, positive: bool = True) -> tuple:
    values = tuple(float(v) for v in values)
    require(len(values) >= 1, name, f"at least one value [{unit}]", values)
    require(
        all(math.isfinite(v) and (v > 0 or not positive) for v in values),
        name,
        f"finite{' and > 0' if positive else ''} [{unit}]",
        values,
    )
    require(
        all(b > a for a, b in zip(values, values[1:])),
        name,
        "strictly increasing (sorted, no repeats)",
        values,
    )
    return values


@dataclass(frozen=True)
class Grid:
    """The sea states of a study: Hs [m], Tp [s] and headings [rad] (MSS: 0 following, pi/2
    beam from port, pi head), each strictly increasing; the spectrum, JONSWAP's gamma, the
    spreading exponent (None: long-crested), the components of each realisation and the
    headings' probabilities (None: equally likely, ASSUMPTION)."""

    hs: tuple
    tp: tuple
    headings: tuple
    spectrum: str = "jonswap"
    gamma: float = 3.3
    spreading: float | None = None
    components: int = 200
    heading_probability: tuple | None = None  # per heading (None: all equally likely)

    def __post_init__(self):
        object.__setattr__(self, "hs", _sorted_grid(self.hs, "grid.hs", "m"))
        if self.heading_probability is not None:
            p = tuple(float(v) for v in self.heading_probability)
            object.__setattr__(self, "heading_probability", p)
            require(
                len(p) == len(self.headings)
                and all(math.isfinite(v) and v >= 0 for v in p)
                and abs(sum(p) - 1.0) <= 1e-6,
                "grid.heading_probability",
                f"{len(self.headings)} probabilities >= 0 (one per heading) summing to 1",
                p,
            )
        object.__setattr__(self, "tp", _sorted_grid(self.tp, "grid.tp", "s"))
        object.__setattr__(
            self, "headings", _sorted_grid(self.headings, "grid.headings", "rad", positive=False)
        )
        # Every sea of the grid is a valid SeaState (spectrum, gamma, Hs and Tp ranges).
        for tp in (self.tp[0], self.tp[-1]):
            self.sea(self.hs[-1], tp, self.headings[0], 0)

    @property
    def heading_weights(self) -> np.ndarray:
        """The headings' probabilities (uniform unless given)."""
        if self.heading_probability is None:
            return np.full(len(self.headings), 1.0 / len(self.headings))
        return np.array(self.heading_probability)

    def sea(self, hs: float, tp: float, heading: float, seed: int) -> SeaState:
        return SeaState(
            hs=hs,
            tp=tp,
            spectrum=self.spectrum,
            gamma=self.gamma,
            heading=heading,
            spreading=self.spreading,
            seed=seed,
            components=self.components,
        )


def hs_steps(step: float, maximum: float) -> tuple:
    """step, 2 step, ... up to ``maximum`` [m]."""
    require(math.isfinite(step) and step > 0, "grid.hs_step_m", "> 0 [m]", step)
    require(
        math.isfinite(maximum) and maximum >= step,
        "grid.hs_max_m",
        f">= the step {step:g} m",
        maximum,
    )
    n = int(math.floor(maximum / step + 1e-9))
    return tuple(round(step * (i + 1), 10) for i in range(n))


@dataclass(frozen=True)
class OperabilityStudy:
    """A whole study (module docstring)."""

    name: str
    crane: Crane
    rao: RaoTable
    crane_position: tuple
    grid: Grid
    controllers: tuple
    criteria: Criteria
    sea_table: SeaStateTable
    speed: float = 0.0
    slew: float = STARBOARD
    start: str = "stationary"
    duration: float = 600.0
    warmup: float = 0.0
    seeds: int = 3
    sample_period: float = 0.01
    design: Design = field(default_factory=Design)
    scale_table: SeaStateTable | None = None  # sea states to name in the report
    crane3d: Crane3d | None = None  # the crane in three dimensions (None: planar)
    mru: Mru | None = None  # the ship's motion reference unit the laws read (None: exact)
    # the wind on the 3-D crane's cargo (None: still air), blowing along each heading's sea
    # when ``wind_along_sea``; its gusts' seed is the wind's plus the sea's
    wind: Wind | None = None
    wind_along_sea: bool = True
    # the persistence of the limits over a series of sea states (None: not asked; not part
    # of the lanes' fingerprint: changing it re-runs nothing)
    weather_windows: object = None  # windows.WeatherWindows
    # landings and lift-offs on a lighter at the grid's headings (None: not asked; not part of
    # the lanes' fingerprint either)
    transfer: object = None  # landing.study.TransferStudy

    def __post_init__(self):
        object.__setattr__(self, "controllers", tuple(self.controllers))
        require(
            self.wind is None or (isinstance(self.wind, Wind) and self.crane3d is not None),
            "wind",
            "a params.wind.Wind on the 3-D crane (model: 3d), or None",
            self.wind,
        )
        if self.mru is not None:  # the lanes read it every whole number of steps
            mru_numbers(self.mru, self.sample_period)
        object.__setattr__(self, "crane_position", tuple(float(v) for v in self.crane_position))
        require(
            len(self.crane_position) == 3
            and all(
                math.isfinite(v) and abs(v) <= top
                for v, top in zip(self.crane_position, MAX_CRANE_OFFSET, strict=False)
            ),
            "ship.crane_position_m",
            f"[x, y, z] from the ship's centre of gravity within +-{MAX_CRANE_OFFSET[0]:g}, "
            f"+-{MAX_CRANE_OFFSET[1]:g}, +-{MAX_CRANE_OFFSET[2]:g} m (ship axes)",
            self.crane_position,
            "crane_position",
        )
        require(len(self.controllers) >= 1, "controllers", "at least one", self.controllers)
        require(self.start in STARTS, "start", " | ".join(STARTS), self.start)
        names = [c.name for c in self.controllers]
        require(len(set(names)) == len(names), "controllers", "with distinct names", names)
        require(
            isinstance(self.seeds, int) and self.seeds >= 1,
            "seeds",
            "a whole number >= 1",
            self.seeds,
        )
        h = self.sample_period
        DelayedFeedback(0.1, h, h)  # checks h's range
        for name, v, lo in (("duration_s", self.duration, h), ("warmup_s", self.warmup, 0.0)):
            require(
                math.isfinite(v) and v >= lo and whole_multiple(v, h),
                name,
                f"a whole number of sample periods h = {h:g} s, >= {lo:g}",
                v,
            )
        for index, c in enumerate(self.controllers):
            require(
                not (c.saturation_aware and self.crane3d is None),
                f"controller {c.name}: saturation_aware",
                "with model: 3d (the planar crane's drive has no rate limiter)",
                c.saturation_aware,
            )
            owner = f"controller {c.name}"
            keys = {"gain": "gain", "delay": "delay_s"}
            if c.kind == "delayed_feedback":
                try:  # the law's checks of k and tau, said of this controller
                    DelayedFeedback(c.gain, c.delay, h)
                except ParameterError as exc:
                    key = keys.get(exc.field, exc.field)
                    raise exc.within(owner, f"controllers[{index}].{key}") from None
            if c.slew_gain is not None:
                require(
                    self.crane3d is not None,
                    f"controller {c.name}: slew_gain",
                    "given only for the crane in three dimensions (model: 3d)",
                    c.slew_gain,
                )
                try:
                    DelayedFeedback(c.slew_gain, c.slew_delay, h)
                except ParameterError as exc:
                    key = {"gain": "slew_gain", "delay": "slew_delay_s"}.get(exc.field, exc.field)
                    raise exc.within(owner, f"controllers[{index}].{key}") from None
        self._check_against_rao()
        self._check_sea_table()
        if self.weather_windows is not None:
            self.weather_windows.check(self.grid.headings, self.grid.tp)

    def _check_against_rao(self) -> None:
        """Every sea of the grid against the RAO table (``seas.rao.check_coverage``: the rule
        a scenario's sea meets too)."""
        g = self.grid
        for tp in g.tp:
            for head in g.headings:
                lo, _ = g.sea(1.0, tp, head, 0).frequency_band()
                check_coverage(self.rao, lo, tp, head, ("grid.tp", "grid.headings"))

    def _check_sea_table(self) -> None:
        t, g = self.sea_table, self.grid
        require(
            t.occurrence_pct is not None,
            f"sea_states {t.name}",
            "a table with occurrences (for percent operability)",
            t.name,
        )
        outside = (t.tp < g.tp[0] - 1e-9) | (t.tp > g.tp[-1] + 1e-9)
        reachable = t.hs_min < g.hs[-1]
        bad = np.nonzero(outside & reachable)[0]
        require(
            bad.size == 0,
            "grid.tp",
            f"covering the periods of the sea states of "
            f"{t.name} that the Hs grid reaches ({', '.join(t.labels[i] for i in bad)} at "
            f"Tp {', '.join(f'{t.tp[i]:g}' for i in bad)} s)",
            f"{g.tp[0]:g}-{g.tp[-1]:g} s",
        )

    # -- sizes and lanes --------------------------------------------------------------------

    @property
    def shape(self) -> tuple:
        """(controllers, headings, Tp, seeds, Hs): the lanes' order."""
        g = self.grid
        return (len(self.controllers), len(g.headings), len(g.tp), self.seeds, len(g.hs))

    @property
    def horizon(self) -> float:
        return self.warmup + self.duration

    @property
    def statistics(self) -> tuple:
        """The lanes' statistics' names: ``lanes.crane3d.STATISTICS`` for the 3-D crane, else
        ``lanes.planar.STATISTICS``."""
        return lanes3d.STATISTICS if self.crane3d is not None else lanes2d.STATISTICS

    @property
    def torque_limit(self) -> float:
        if self.criteria.luff_torque is not None:
            return self.criteria.luff_torque
        return TORQUE_LIMIT_OVER_STATIC * abs(self.static_torque)

    @property
    def static_torque(self) -> float:
        return float(holding_torque(self.crane.boom.luff_angle, 0.0, self.crane))

    def unit_motion(self, heading: int, tp: int, seed: int) -> MotionComponents:
        """The motion of the realisation at Hs = 1 m at the crane's station (module
        docstring): in the plane of the slewed crane, or for the 3-D crane in the frame of a
        crane over the starboard side, the crane slewed in it (``crane3d.slew_angle``)."""
        g = self.grid
        sea = g.sea(1.0, g.tp[tp], g.headings[heading], seed)
        if self.crane3d is not None:
            return crane_motion(sea, self.rao, self.crane_position, self.speed, STARBOARD)
        return crane_motion(sea, self.rao, self.crane_position, self.speed, self.slew)

    def unit_wind(self, heading: int, seed: int) -> WindComponents | None:
        """The wind of the realisation ``seed`` at the grid's heading ``heading`` (the same at
        every Hs and Tp: ASSUMPTION, the study's wind is one condition), in the frame of the
        3-D crane over the starboard side; None in still air."""
        if self.wind is None:
            return None
        w = self.wind
        along = self.grid.headings[heading] if self.wind_along_sea else w.heading
        return wind_components(replace(w, heading=float(along), seed=w.seed + seed), STARBOARD)

    def fingerprint(self) -> str:
        return hashlib.sha256(pickle.dumps(self, protocol=4)).hexdigest()
