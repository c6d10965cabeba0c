"""Operability: in which seas the crane can work, uncontrolled and under delayed feedback, and
with which gains.

A study (``OperabilityStudy``, read from a study file by ``cranedrake.study_file``) is a grid
of sea states, significant height Hs x peak period Tp x wave heading, each realised with
``seeds`` seeds, times a list of controllers. Every (controller, heading, Tp, seed, Hs) is one
lane of the batch engine (``cranedrake.batch``: the planar crane slewed to ``slew`` over the
side, the ship's motion at the crane from its RAOs, ``seas.ship_motion.crane_motion``; or,
with ``crane3d``, ``cranedrake.batch3d``: the slewing crane with its out-of-plane swing and
its drives' limits, a slew law per controller), run for ``warmup`` + ``duration`` seconds
from rest; the statistics count the last ``duration``. The lanes run as a resumable study
(``cranedrake.study``), in-process or on Dask.

A realisation scales with Hs exactly (the amplitudes are sqrt(2 S(w) dw), S proportional to
Hs^2, its band independent of Hs), so each (heading, Tp, seed) is realised once at Hs = 1 m
and scaled: the lanes of one Hs column see the same waves, larger.

**Cells and criteria** (``evaluate``). Per cell (controller, heading, Tp, Hs), across seeds:
the mean and spread of the significant swing (2 sigma), the mean and largest observed peak,
and the most probable maximum over the duration of a narrow-banded Gaussian swing,
MPM = sigma sqrt(2 ln N) with N = duration / T the swing's cycles (T the pendulum's period).
The criteria: significant swing at each of the thresholds (one operability figure each),
MPM against a largest swing, the cargo's excursion from under the tip l sin(MPM), the luff
(and, in 3-D, slew) rate's and torque's peaks against the drives' limits (largest over seeds;
in 3-D any saturation fails), and no strike (any seed). In 3-D the swing is the swing vector's
(``_measures``). Each gives a utilisation (value / limit); the cell is workable when every one is <= 1
and no seed struck the boom or asked for a tip beyond reach; the largest names the
governing criterion.

**Limiting Hs** per (controller, threshold, heading, Tp): the largest grid Hs below which every
cell is workable (0 if the first fails; the grid's top, flagged, if none fails). **Percent
operability**: over the sea-state table (``seas.sea_tables``), the limiting Hs interpolated to
each sea state's period; the headline figure averages the study's headings (each equally
likely: ASSUMPTION, a sea area's heading statistics can replace it).

**The frequency-domain companion** (``seas.linear``): eq 5.6's closed loop with its delay,
driven by the crane-tip motion spectrum from the RAOs (stationary; ``significant_from_inputs``)
screens the grid and designs the gains. The comparison with the nonlinear runs is made on the
same realisations (``linear_swing_history``, over the same window): at the smallest Hs they
must agree (the model's test); as Hs grows, where they part is the nonlinearity.

**Gain design** (``design_gains``): for each (heading, Tp), over a grid of (k, tau) and k = 0
(the controller off), the pair with the largest linear limiting Hs, the Hs at which the linear
significant swing reaches the threshold or the linear luff rate's most probable maximum
reaches its limit (``seas.linear.boom_rate_transfer``), among those whose rightmost root (eq
5.6, with the sampled delay's mean lag tau + h/2) has a damping ratio of at least
``min_damping_ratio``; then run in the time domain as the "designed" controller, a gain
schedule over (heading, Tp).

**Recovery** (``recovery``): the delayed loop may lose stability through a subcritical Hopf
bifurcation, stable to small swings but not to large ones. In a calm sea, released from
theta_0, does the nonlinear loop return to rest? For the thesis's gains, the designed ones and
each moved near its stability boundary (same k, tau moved towards the first unstable delay
until the decay rate is a tenth of the nominal one), the largest theta_0 from which every
release up to it returns.
"""

from __future__ import annotations

import hashlib
import math
import pickle
import time
from dataclasses import dataclass, field

import numpy as np

from . import batch, batch3d, stability
from .params import Crane, DelayedFeedback, require
from .params.crane3d import Crane3d, SwingFeedback
from .seas import linear
from .seas.rao import RaoTable
from .seas.sea_tables import SeaStateTable
from .seas.ship_motion import STARBOARD, MotionComponents, calm, crane_motion
from .seas.waves import SeaState
from .study import run_study
from .systems.boom_cargo_plant import holding_torque
from .systems.crane3d_plant import holding_torques_3d

#: Frequency points of the stationary spectral estimates (the uncontrolled resonance with
#: mu = 1e-3 1/s converges to 1e-4 relative on them).
SPECTRAL_POINTS = 20_000
#: The controller kinds of a study.
KINDS = ("none", "delayed_feedback", "designed")


@dataclass(frozen=True)
class Controller:
    """One controller of a study: ``none`` (the boom fixed on the deck), ``delayed_feedback``
    with its gain k and delay tau [s], or ``designed`` (``design_gains``)."""

    name: str
    kind: str
    gain: float | None = None
    delay: float | None = None
    slew_gain: float | None = None  # the 3-D crane's slew law k_s (None: the slew held)
    slew_delay: float | None = None

    def __post_init__(self):
        require(self.kind in KINDS, f"controller {self.name}: type", " | ".join(KINDS),
                self.kind)
        if self.kind == "delayed_feedback":
            require(self.gain is not None and self.delay is not None,
                    f"controller {self.name}", "given a gain and a delay_s",
                    (self.gain, self.delay))
        require((self.slew_gain is None) == (self.slew_delay is None),
                f"controller {self.name}", "given both slew_gain and slew_delay_s, or neither",
                (self.slew_gain, self.slew_delay))


@dataclass(frozen=True)
class Criteria:
    """The limits a workable cell stays within (module docstring); None: not a criterion,
    except ``luff_torque``, whose None is ``TORQUE_LIMIT_OVER_STATIC`` times the boom's static
    moment (a drive always has a torque limit). Angles [rad], lengths [m], rates [rad/s],
    torques [N m]."""

    significant_swing: tuple = (math.radians(2.0), math.radians(5.0))
    max_swing: float | None = None
    max_excursion: float | None = None
    luff_rate: float | None = None
    luff_torque: float | None = None
    no_strike: bool = True

    def __post_init__(self):
        object.__setattr__(self, "significant_swing", tuple(self.significant_swing))
        require(len(self.significant_swing) >= 1
                and all(math.isfinite(v) and v > 0 for v in self.significant_swing)
                and list(self.significant_swing) == sorted(set(self.significant_swing)),
                "criteria.significant_swing", "one or more increasing angles > 0",
                self.significant_swing)
        for name in ("max_swing", "max_excursion", "luff_rate", "luff_torque"):
            v = getattr(self, name)
            require(v is None or (math.isfinite(v) and v > 0), f"criteria.{name}",
                    "> 0 (or null: not a criterion)", v)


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

    def __post_init__(self):
        object.__setattr__(self, "gains", tuple(float(g) for g in self.gains))
        object.__setattr__(self, "delay_fractions",
                           tuple(float(f) for f in self.delay_fractions))
        require(len(self.gains) >= 1 and all(0 < abs(g) < 1 for g in self.gains),
                "design.gains", "one or more gains with 0 < |k| < 1", self.gains)
        require(len(self.delay_fractions) >= 1 and all(0 < f <= 2 for f in self.delay_fractions),
                "design.delay_fractions", "one or more tau / T in (0, 2]", self.delay_fractions)
        require(0 <= self.min_damping_ratio < 1, "design.min_damping_ratio", "in [0, 1)",
                self.min_damping_ratio)
        require(isinstance(self.points, int) and self.points >= 200, "design.points",
                "a whole number >= 200", self.points)


def _sorted_grid(values, name: str, unit: str, positive: bool = True) -> tuple:
    values = tuple(float(v) for v in values)
    require(len(values) >= 1, name, f"at least one value [{unit}]", values)
    require(all(math.isfinite(v) and (v > 0 or not positive) for v in values), name,
            f"finite{' and > 0' if positive else ''} [{unit}]", values)
    require(all(b > a for a, b in zip(values, values[1:])), name,
            "strictly increasing (sorted, no repeats)", values)
    return values


@dataclass(frozen=True)
class Grid:
    """The sea states of a study: Hs [m], Tp [s] and headings [rad] (MSS: 0 following, pi/2
    beam from port, pi head), each strictly increasing; the spectrum, JONSWAP's gamma, the
    spreading exponent (None: long-crested) and the components of each realisation."""

    hs: tuple
    tp: tuple
    headings: tuple
    spectrum: str = "jonswap"
    gamma: float = 3.3
    spreading: float | None = None
    components: int = 200

    def __post_init__(self):
        object.__setattr__(self, "hs", _sorted_grid(self.hs, "grid.hs", "m"))
        object.__setattr__(self, "tp", _sorted_grid(self.tp, "grid.tp", "s"))
        object.__setattr__(self, "headings", _sorted_grid(self.headings, "grid.headings", "rad",
                                                          positive=False))
        # Every sea of the grid is a valid SeaState (spectrum, gamma, Hs and Tp ranges).
        for tp in (self.tp[0], self.tp[-1]):
            self.sea(self.hs[-1], tp, self.headings[0], 0)

    def sea(self, hs: float, tp: float, heading: float, seed: int) -> SeaState:
        return SeaState(hs=hs, tp=tp, spectrum=self.spectrum, gamma=self.gamma,
                        heading=heading, spreading=self.spreading, seed=seed,
                        components=self.components)


def hs_steps(step: float, maximum: float) -> tuple:
    """step, 2 step, ... up to ``maximum`` [m]."""
    require(math.isfinite(step) and step > 0, "grid.hs_step_m", "> 0 [m]", step)
    require(math.isfinite(maximum) and maximum >= step, "grid.hs_max_m",
            f">= the step {step:g} m", maximum)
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
    duration: float = 600.0
    warmup: float = 100.0
    seeds: int = 3
    sample_period: float = 0.01
    design: Design = field(default_factory=Design)
    scale_table: SeaStateTable | None = None  # sea states to name in the report
    crane3d: Crane3d | None = None  # the crane in three dimensions (None: planar)

    def __post_init__(self):
        object.__setattr__(self, "controllers", tuple(self.controllers))
        object.__setattr__(self, "crane_position", tuple(float(v) for v in self.crane_position))
        require(len(self.controllers) >= 1, "controllers", "at least one", self.controllers)
        names = [c.name for c in self.controllers]
        require(len(set(names)) == len(names), "controllers", "with distinct names", names)
        require(isinstance(self.seeds, int) and self.seeds >= 1, "seeds", "a whole number >= 1",
                self.seeds)
        h = self.sample_period
        DelayedFeedback(0.1, h, h)  # checks h's range
        for name, v, lo in (("duration_s", self.duration, h), ("warmup_s", self.warmup, 0.0)):
            steps = v / h
            require(math.isfinite(v) and v >= lo and abs(steps - round(steps)) < 1e-9 * max(
                1.0, steps), name, f"a whole number of sample periods h = {h:g} s, >= {lo:g}",
                v)
        for c in self.controllers:
            if c.kind == "delayed_feedback":
                DelayedFeedback(c.gain, c.delay, h)  # named errors for k, tau
            if c.slew_gain is not None:
                require(self.crane3d is not None, f"controller {c.name}: slew_gain",
                        "given only for the crane in three dimensions (model: 3d)", c.slew_gain)
                DelayedFeedback(c.slew_gain, c.slew_delay, h)
        self._check_against_rao()
        self._check_sea_table()

    def _check_against_rao(self) -> None:
        """Every sea's waves above the RAO table's lowest frequency (the ship's response there,
        heave and roll resonance, cannot be guessed) and its peak below the highest (the
        short waves of a spectrum's tail beyond the table meet a ship that hardly moves; the
        table's last value is used there); every heading inside the table's headings (or the
        table goes round the circle)."""
        w_lo, w_hi = float(self.rao.omega[0]), float(self.rao.omega[-1])
        g = self.grid
        for tp in g.tp:
            lo, _ = g.sea(1.0, tp, g.headings[0], 0).frequency_band()
            require(lo >= w_lo * (1 - 1e-9) and 2 * math.pi / tp <= w_hi, "grid.tp",
                    f"within the RAO table {self.rao.name}'s frequencies "
                    f"{w_lo:.3f}-{w_hi:.3f} rad/s: a Tp of {tp:g} s has its peak at "
                    f"{2 * math.pi / tp:.3f} rad/s and waves down to {lo:.3f} rad/s", tp)
        heads = self.rao.heading
        steps = np.diff(np.append(heads, heads[0] + 2 * np.pi))
        full = heads.size >= 2 and np.max(steps) <= 2 * np.min(steps) + 1e-9
        if not full:
            for head in g.headings:
                b = (head - heads[0]) % (2 * np.pi) + heads[0]
                require(b <= heads[-1] + 1e-9, "grid.headings", f"within the RAO table "
                        f"{self.rao.name}'s headings {math.degrees(heads[0]):g}-"
                        f"{math.degrees(heads[-1]):g} deg", math.degrees(head))

    def _check_sea_table(self) -> None:
        t, g = self.sea_table, self.grid
        require(t.occurrence_pct is not None, f"sea_states {t.name}",
                "a table with occurrences (for percent operability)", t.name)
        outside = (t.tp < g.tp[0] - 1e-9) | (t.tp > g.tp[-1] + 1e-9)
        reachable = t.hs_min < g.hs[-1]
        bad = np.nonzero(outside & reachable)[0]
        require(bad.size == 0, "grid.tp", f"covering the periods of the sea states of "
                f"{t.name} that the Hs grid reaches ({', '.join(t.labels[i] for i in bad)} at "
                f"Tp {', '.join(f'{t.tp[i]:g}' for i in bad)} s)",
                f"{g.tp[0]:g}-{g.tp[-1]:g} s")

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
        """The lanes' statistics' names: ``batch3d.STATISTICS`` for the 3-D crane, else
        ``batch.STATISTICS``."""
        return batch3d.STATISTICS if self.crane3d is not None else batch.STATISTICS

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

    def fingerprint(self) -> str:
        return hashlib.sha256(pickle.dumps(self, protocol=4)).hexdigest()


class OperabilityLanes:
    """The study's lanes as a ``cranedrake.study`` lane source; ``feedbacks[c][j][i]`` is the
    ``DelayedFeedback`` (or None) of controller c at heading j and Tp i (``feedback_table``).
    A worker realises each (heading, Tp, seed) once (kept while its chunks need it)."""

    def __init__(self, study: OperabilityStudy, feedbacks):
        self.study, self.feedbacks = study, feedbacks
        self._cache: dict = {}

    def __getstate__(self):
        return {"study": self.study, "feedbacks": self.feedbacks}

    def __setstate__(self, state):
        self.__init__(state["study"], state["feedbacks"])

    def __len__(self) -> int:
        return int(np.prod(self.study.shape))

    @property
    def components(self) -> int:
        return self.study.grid.components

    @property
    def statistics(self) -> tuple:
        return self.study.statistics

    def fingerprint(self) -> str:
        return hashlib.sha256(pickle.dumps((self.study, self.feedbacks), protocol=4)).hexdigest()

    def _unit(self, j: int, i: int, s: int) -> MotionComponents:
        key = (j, i, s)
        if key not in self._cache:
            if len(self._cache) > 64:
                self._cache.clear()
            self._cache[key] = self.study.unit_motion(j, i, s)
        return self._cache[key]

    def lanes(self, start: int, stop: int) -> list:
        st = self.study
        out = []
        for index in range(start, stop):
            c, j, i, s, k = np.unravel_index(index, st.shape)
            unit = self._unit(int(j), int(i), int(s))
            hs = st.grid.hs[k]
            motion = MotionComponents(c=unit.c * hs, omega=unit.omega)
            fb = self.feedbacks[c][j][i]
            if st.crane3d is None:
                out.append(batch.Lane(st.crane, motion, fb))
            else:
                out.append(batch3d.Lane3d(st.crane3d, motion, fb))
        return out


# -- the gain design -------------------------------------------------------------------------

@dataclass
class GainSchedule:
    """The designed gains per (heading, Tp): k (0: the controller off, the boom fixed), tau
    [s], the damping ratio of the rightmost root, the linear significant swing and luff rate
    per metre of Hs, and the linear limiting Hs [m] at the design's threshold ``threshold``
    [rad]. ``tradeoff`` [m]: for each candidate k (``candidates_k``, 0 first) its best linear
    limiting Hs over the delays searched at each (heading, Tp) (NaN: no delay met the damping
    margin)."""

    gain: np.ndarray  # (headings, Tp)
    delay: np.ndarray
    damping_ratio: np.ndarray
    swing_per_m: np.ndarray
    rate_per_m: np.ndarray
    limiting_hs: np.ndarray
    threshold: float
    candidates_k: np.ndarray
    tradeoff: np.ndarray  # (k candidates, headings, Tp)


def spectral_inputs(study: OperabilityStudy, points: int) -> list:
    """``seas.linear.spectral_inputs`` per (heading, Tp) at Hs = 1 m."""
    g = study.grid
    return [[linear.spectral_inputs(g.sea(1.0, tp, head, 0), study.rao, study.crane_position,
                                    study.speed, points=points, slew=study.slew)
             for tp in g.tp] for head in g.headings]


def linear_limiting_hs(study: OperabilityStudy, swing_per_m, rate_per_m, threshold: float):
    """The Hs at which the linear significant swing reaches ``threshold`` or, when the study
    has a luff rate criterion, the linear most probable maximum of the luff rate reaches it
    (both grow in proportion to Hs)."""
    with np.errstate(divide="ignore"):
        lim = threshold / np.asarray(swing_per_m, dtype=float)
        if study.criteria.luff_rate is not None:
            mpm = most_probable_maximum(rate_per_m, study.duration, study.crane.cargo.period)
            lim = np.minimum(lim, study.criteria.luff_rate / mpm)
    return lim


def design_gains(study: OperabilityStudy, fine=None, threshold: float | None = None
                 ) -> GainSchedule:
    """The gain schedule (module docstring): at each (heading, Tp), of k = 0 (off) and every
    (k, tau) of the search whose damping ratio meets the margin, the one with the largest
    linear limiting Hs at ``threshold`` (default: the largest significant-swing limit).
    ``fine``: ``spectral_inputs(study, SPECTRAL_POINTS)`` if already made."""
    d, g, c = study.design, study.grid, study.crane.cargo
    h = study.sample_period
    threshold = max(study.criteria.significant_swing) if threshold is None else threshold
    fine = spectral_inputs(study, SPECTRAL_POINTS) if fine is None else fine
    inputs = spectral_inputs(study, d.points)
    delays = np.unique(np.maximum(1, np.round(np.array(d.delay_fractions) * c.period / h)) * h)
    ks = np.array(d.gains)
    ratio = stability.damping_map(ks, delays + h / 2, c.natural_frequency,
                                  c.damping).damping_ratio  # (k, tau)
    shape = (len(g.headings), len(g.tp))
    off = np.array([[linear.significant_from_inputs(fine[j][i], study.crane, None)
                     for i in range(shape[1])] for j in range(shape[0])])
    best = dict(gain=np.zeros(shape), delay=np.zeros(shape), damping_ratio=np.full(shape, np.nan),
                swing_per_m=off, rate_per_m=np.zeros(shape),
                limiting_hs=linear_limiting_hs(study, off, 0.0, threshold))
    tradeoff = np.full((ks.size + 1,) + shape, np.nan)
    tradeoff[0] = best["limiting_hs"]
    for a, k in enumerate(ks):
        for b, tau in enumerate(delays):
            if not ratio[a, b] >= d.min_damping_ratio:
                continue
            fb = DelayedFeedback(float(k), float(tau), h)
            for j, i in np.ndindex(*shape):
                sw = linear.significant_from_inputs(inputs[j][i], study.crane, fb)
                rt = linear.boom_rate_from_inputs(inputs[j][i], study.crane, fb)
                lim = float(linear_limiting_hs(study, sw, rt, threshold))
                if not lim <= tradeoff[a + 1, j, i]:  # NaN or larger: keep the larger
                    tradeoff[a + 1, j, i] = lim
                if lim > best["limiting_hs"][j, i]:
                    best["limiting_hs"][j, i], best["swing_per_m"][j, i] = lim, sw
                    best["rate_per_m"][j, i] = rt
                    best["gain"][j, i], best["delay"][j, i] = k, tau
                    best["damping_ratio"][j, i] = ratio[a, b]
    return GainSchedule(threshold=threshold, candidates_k=np.concatenate([[0.0], ks]),
                        tradeoff=tradeoff, **best)


def feedback_table(study: OperabilityStudy, schedule: GainSchedule | None):
    """feedbacks[c][j][i] for ``OperabilityLanes`` (module docstring)."""
    h = study.sample_period
    g = study.grid
    table = []
    for ctrl in study.controllers:
        rows = []
        for j in range(len(g.headings)):
            row = []
            for i in range(len(g.tp)):
                if ctrl.kind == "none":
                    luff = None
                elif ctrl.kind == "delayed_feedback":
                    luff = DelayedFeedback(ctrl.gain, ctrl.delay, h)
                elif schedule.gain[j, i] == 0.0:  # the design switched the controller off
                    luff = None
                else:
                    luff = DelayedFeedback(float(schedule.gain[j, i]),
                                           float(schedule.delay[j, i]), h)
                if study.crane3d is None:
                    row.append(luff)
                    continue
                slew = (None if ctrl.slew_gain is None
                        else DelayedFeedback(ctrl.slew_gain, ctrl.slew_delay, h))
                if ctrl.kind == "designed" and slew is None:
                    slew = luff  # eq 5.6 holds for the out-of-plane swing as for the in-plane
                row.append(None if luff is None and slew is None
                           else SwingFeedback(luff, slew))
            rows.append(row)
        table.append(rows)
    return table


# -- evaluation ------------------------------------------------------------------------------

@dataclass
class Evaluation:
    """Per cell (controller, heading, Tp, Hs) across seeds, and per threshold t of the
    significant swing the governing criterion and workability (module docstring)."""

    sig_mean: np.ndarray  # (C, J, I, K) [rad]
    sig_spread: np.ndarray  # standard deviation over seeds [rad]
    mpm: np.ndarray  # most probable maximum [rad]
    peak_mean: np.ndarray
    peak_max: np.ndarray
    rate_max: np.ndarray  # [rad/s]
    torque_max: np.ndarray  # largest |torque| [N m] (0 uncontrolled: the boom on its brake)
    strikes: np.ndarray  # seeds that struck the boom
    unreachable: np.ndarray  # seeds whose law asked for a tip beyond reach
    utilisation: np.ndarray  # (T, criteria, C, J, I, K)
    workable: np.ndarray  # (T, C, J, I, K) bool
    governing: np.ndarray  # (T, C, J, I, K) criterion names
    limiting_hs: np.ndarray  # (T, C, J, I) [m]
    at_top: np.ndarray  # (T, C, J, I) bool: no cell failed up to the grid's top
    percent: np.ndarray  # (T, C, J): percent operability over the sea-state table


CRITERIA = ("significant swing", "largest swing", "excursion", "luff rate", "luff torque",
            "slew rate", "slew torque")


def most_probable_maximum(significant, duration: float, period: float):
    """sigma sqrt(2 ln N), sigma = significant / 2, N = duration / period (>= 1 cycle)."""
    n = max(duration / period, math.e)
    return 0.5 * np.asarray(significant) * math.sqrt(2.0 * math.log(n))


def limiting_hs(hs, workable) -> tuple:
    """(limiting Hs, at the grid's top) along the last axis of ``workable`` (module
    docstring)."""
    hs = np.asarray(hs, dtype=float)
    ok = np.cumprod(np.asarray(workable, dtype=bool), axis=-1).astype(bool)
    count = ok.sum(axis=-1)
    lim = np.where(count > 0, hs[np.maximum(count - 1, 0)], 0.0)
    return lim, count == hs.size


def _measures(study: OperabilityStudy, stats: np.ndarray) -> dict:
    """Per lane (``OperabilityStudy.shape``) what the criteria read: the swing (planar: theta;
    3-D: the swing vector, sqrt(theta^2 + phi_c^2), its significant value from both planes'
    variances and its peak bounded by both planes' peaks), and per drive its utilisation
    of the rate and torque limits. For the 3-D crane the limits are its drives' (a demand
    beyond a limit saturates: the utilisation is then 1 + the fraction of the window spent
    there, so that any saturation fails the cell); for the planar crane the luff rate and
    torque against the criteria, the boom fixed (on its brake, no torque) when uncontrolled."""
    names = study.statistics
    s = np.asarray(stats).reshape(study.shape + (len(names),))
    col = {name: s[..., j] for j, name in enumerate(names)}
    out = {"unreachable": ~np.isfinite(col["peak_theta"]),
           "struck": np.isfinite(col["strike_time"]), "theta_sig": col["significant_theta"]}
    controlled = np.array([c.kind != "none" for c in study.controllers])[:, None, None, None,
                                                                          None]
    zero = np.zeros(study.shape)
    if study.crane3d is None:
        out["sig"], out["peak"] = col["significant_theta"], col["peak_theta"]
        rate = np.nan_to_num(col["peak_boom_rate"], nan=np.inf)
        torque = abs(study.static_torque) + np.nan_to_num(col["peak_torque_change"],
                                                          nan=np.inf)
        cr = study.criteria
        out["rate"] = np.where(controlled, rate, 0.0)
        out["torque"] = np.where(controlled, torque, 0.0)
        out["u_luff_rate"] = zero if cr.luff_rate is None else out["rate"] / cr.luff_rate
        out["u_luff_torque"] = out["torque"] / study.torque_limit
        out["u_slew_rate"] = out["u_slew_torque"] = zero
        return out
    out["sig"] = np.hypot(col["significant_theta"], col["significant_phi"])
    out["peak"] = np.hypot(col["peak_theta"], col["peak_phi"])
    lim = study.crane3d.limits
    static = holding_torques_3d(study.crane3d, study.crane3d.slew_angle,
                                study.crane.boom.luff_angle)
    for axis, i in (("luff", 1), ("slew", 0)):
        rate = np.nan_to_num(col[f"peak_{axis}_rate"], nan=np.inf)
        torque = abs(float(static[i])) + np.nan_to_num(col[f"peak_{axis}_torque_change"],
                                                       nan=np.inf)
        for kind, value in (("rate", rate), ("torque", torque)):
            limit = getattr(lim, f"{axis}_{kind}")
            saturated = col[f"{axis}_{kind}_saturated_s"]
            u = np.where(saturated > 0, 1.0 + saturated / study.duration, value / limit)
            out[f"u_{axis}_{kind}"] = np.nan_to_num(u, nan=np.inf)
        if axis == "luff":
            out["rate"], out["torque"] = rate, torque
    return out


def evaluate(study: OperabilityStudy, stats: np.ndarray) -> Evaluation:
    """Cells, criteria, limiting Hs and percent operability from the lanes' statistics
    (``batch.STATISTICS`` or ``batch3d.STATISTICS`` columns, the lanes in
    ``OperabilityStudy.shape`` order; ``_measures``)."""
    cr, g = study.criteria, study.grid
    m = _measures(study, stats)
    unreachable, struck = m["unreachable"], m["struck"]
    sig = np.where(unreachable, np.nan, m["sig"])
    sig_mean = np.nanmean(np.where(unreachable.all(axis=3, keepdims=True), 0.0, sig), axis=3)
    finite = np.isfinite(sig).sum(axis=3)
    deviation = np.where(np.isfinite(sig), sig - sig_mean[:, :, :, None, :], 0.0)
    sig_spread = np.sqrt(np.sum(deviation**2, axis=3) / np.maximum(finite - 1, 1))
    peak = np.where(unreachable, np.nan, m["peak"])
    with np.errstate(all="ignore"):
        peak_mean = np.nanmean(peak, axis=3)
        peak_max = np.nanmax(peak, axis=3)
    rate_max = np.max(m["rate"], axis=3)
    torque_max = np.max(m["torque"], axis=3)
    mpm = most_probable_maximum(sig_mean, study.duration, study.crane.cargo.period)
    excursion = study.crane.cargo.cable_length * np.sin(np.minimum(mpm, math.pi / 2))
    strikes = struck.sum(axis=3)
    unreach = unreachable.sum(axis=3)

    def ratio(value, limit):
        return np.zeros_like(sig_mean) if limit is None else value / limit

    fixed = [ratio(mpm, cr.max_swing), ratio(excursion, cr.max_excursion)] + [
        np.max(m[f"u_{name}"], axis=3) for name in ("luff_rate", "luff_torque", "slew_rate",
                                                     "slew_torque")]
    util, workable, governing = [], [], []
    for t in cr.significant_swing:
        u = np.stack([sig_mean / t] + fixed)  # (criteria, C, J, I, K)
        name = np.array(CRITERIA)[np.argmax(u, axis=0)]
        bad_strike = (strikes > 0) if cr.no_strike else np.zeros_like(strikes, dtype=bool)
        name = np.where(unreach > 0, "reach", np.where(bad_strike, "strike", name))
        ok = (np.max(u, axis=0) <= 1.0) & ~bad_strike & (unreach == 0)
        util.append(u)
        workable.append(ok)
        governing.append(name)
    workable = np.array(workable)
    lim, top = limiting_hs(g.hs, workable)
    table = study.sea_table
    percent = np.zeros(lim.shape[:3])
    for idx in np.ndindex(*lim.shape[:3]):
        at_tp = np.interp(table.tp, g.tp, lim[idx])
        percent[idx] = table.percent_operable(at_tp)
    return Evaluation(sig_mean=sig_mean, sig_spread=sig_spread, mpm=mpm, peak_mean=peak_mean,
                      peak_max=peak_max, rate_max=rate_max, torque_max=torque_max,
                      strikes=strikes, unreachable=unreach, utilisation=np.array(util),
                      workable=workable, governing=np.array(governing), limiting_hs=lim,
                      at_top=top, percent=percent)


# -- the linear companion --------------------------------------------------------------------

@dataclass
class LinearCompanion:
    """The frequency-domain companion: ``spectral`` (C, J, I) the stationary linear
    significant swing per metre of Hs; ``same_realisation`` (C, J, I, S) the linear
    significant swing per metre of Hs of each realisation over the runs' window
    (``linear_swing_history``)."""

    spectral: np.ndarray
    same_realisation: np.ndarray


def linear_companion(study: OperabilityStudy, feedbacks, inputs, lanes: OperabilityLanes,
                     every: float = 0.2) -> LinearCompanion:
    """The companion of the module docstring; for the 3-D crane its in-plane swing, the
    linear model in the plane the boom is slewed to, under the luff law."""
    shape = study.shape
    spectral = np.zeros(shape[:3])
    same = np.zeros(shape[:4])
    t = np.arange(study.warmup, study.horizon + 1e-9, every)
    g = study.grid
    for c, j, i in np.ndindex(*shape[:3]):
        fb = feedbacks[c][j][i]
        if isinstance(fb, SwingFeedback):
            fb = fb.luff
        spectral[c, j, i] = linear.significant_from_inputs(inputs[j][i], study.crane, fb)
        for s in range(study.seeds):
            if study.crane3d is None:
                motion = lanes._unit(j, i, s)
            else:
                motion = crane_motion(g.sea(1.0, g.tp[i], g.headings[j], s), study.rao,
                                      study.crane_position, study.speed, study.slew)
            theta = linear.linear_swing_history(motion, study.crane, t, fb)
            same[c, j, i, s] = 2.0 * np.std(theta)
    return LinearCompanion(spectral=spectral, same_realisation=same)


# -- recovery from a large swing -------------------------------------------------------------

@dataclass
class Recovery:
    """Per tested loop: its name, k, tau [s], decay rate -Re(s) [1/s] of eq 5.6's rightmost
    root (tau + h/2), and the largest release angle from which every release up to it
    returned to rest [rad] (``largest_return``), and why the next one did not."""

    name: str
    gain: float
    delay: float
    decay: float
    largest_return: float
    failure: str


def _decay(crane: Crane, k: float, tau: float, h: float) -> float:
    c = crane.cargo
    return -stability.rightmost_root(k, tau + h / 2, c.natural_frequency, c.damping).real


def near_boundary(crane: Crane, fb: DelayedFeedback, fraction: float = 0.1) -> DelayedFeedback:
    """The same k with tau moved towards its first unstable delay until the decay rate is
    ``fraction`` of the nominal one (bisection on whole sample periods)."""
    c, h = crane.cargo, fb.sample_period
    nominal = _decay(crane, fb.gain, fb.delay, h)
    target = fraction * nominal
    tau_b = stability.first_instability_delay(fb.gain, c.natural_frequency, c.damping,
                                              2.0 * c.period) - h / 2
    lo, hi = fb.delay, max(tau_b, fb.delay + h)
    while hi - lo > 1.5 * h:  # decay(lo) > target >= decay(hi)
        mid = round(0.5 * (lo + hi) / h) * h
        if _decay(crane, fb.gain, mid, h) > target:
            lo = mid
        else:
            hi = mid
    return DelayedFeedback(fb.gain, round(lo / h) * h, h)


def recovery(crane: Crane, loops, angles=None, tail: float = 120.0,
             settle_decays: float = 6.0) -> list:
    """For each (name, DelayedFeedback) of ``loops``: released in a calm sea from each angle
    of ``angles`` [rad] (default 0.05 to 1.5 rad), does the loop return to rest? Each loop
    runs for ``settle_decays`` e-foldings of its linear decay (at least 600 s) and ``tail``
    seconds more; returned means the largest swing over the tail is below 2 % of the release
    (the linear loop's would be e^-6 = 0.25 %), with no strike and the tip within reach
    (module docstring)."""
    angles = np.round(np.arange(0.05, 1.5001, 0.05), 6) if angles is None else np.asarray(angles)
    out = []
    for name, fb in loops:
        h = fb.sample_period
        decay = _decay(crane, fb.gain, fb.delay, h)
        require(decay > 0, f"recovery of {name}", "a stable loop (eq 5.6)", decay)
        horizon = math.ceil((max(600.0, settle_decays / decay) + tail) / h) * h
        lanes = [batch.Lane(crane, calm(), fb, theta0=float(a)) for a in angles]
        res = batch.run_batch(lanes, horizon, statistics_from=horizon - tail)
        row, hit = res.peak_theta, np.isfinite(res.strike_time)
        returned = np.isfinite(row) & (row < 0.02 * angles) & ~hit
        n = int(np.argmin(returned)) if not returned.all() else angles.size
        largest = float(angles[n - 1]) if n > 0 else 0.0
        if n == angles.size:
            why = f"returned from every release up to {angles[-1]:g} rad"
        elif not np.isfinite(row[n]):
            why = f"at {angles[n]:g} rad the law asked for a tip beyond the boom's reach"
        elif hit[n]:
            why = f"at {angles[n]:g} rad the cargo struck the boom"
        else:
            why = (f"at {angles[n]:g} rad the swing was still {row[n]:.3g} rad after "
                   f"{horizon:g} s")
        out.append(Recovery(name, fb.gain, fb.delay, decay, largest, why))
    return out


# -- the whole study -------------------------------------------------------------------------

@dataclass
class OperabilityResult:
    """A finished study: its evaluation, the linear companion, the gain schedule (None without
    a designed controller), the recovery table, the lanes' statistics and the study's run."""

    study: OperabilityStudy
    evaluation: Evaluation
    companion: LinearCompanion
    schedule: GainSchedule | None
    recovery: list
    stats: np.ndarray
    run: object  # cranedrake.study.StudyResult
    wall_s: float = 0.0

    def column(self, name: str) -> np.ndarray:
        """One statistic of every lane, shaped (controllers, headings, Tp, seeds, Hs)."""
        names = self.study.statistics
        return self.stats.reshape(self.study.shape + (-1,))[..., names.index(name)]

    def controller_index(self, kind: str, name: str | None = None):
        for c, ctrl in enumerate(self.study.controllers):
            if ctrl.kind == kind and (name is None or ctrl.name == name):
                return c
        return None

    def threshold_index(self, degrees: float):
        for t, v in enumerate(self.study.criteria.significant_swing):
            if abs(math.degrees(v) - degrees) < 1e-9:
                return t
        return None

    def linear_vs_nonlinear(self) -> np.ndarray:
        """|nonlinear - linear| / linear of each realisation's significant swing at the
        smallest Hs (C, J, I, S)."""
        hs0 = self.study.grid.hs[0]
        nl = self.column("significant_theta")[..., 0]
        lin = self.companion.same_realisation * hs0
        return np.abs(nl - lin) / lin


def recovery_loops(study: OperabilityStudy, schedule: GainSchedule | None) -> list:
    """The loops of the recovery question: each fixed-gain controller of the study and the
    designed one at the Tp nearest 10 s of the first heading, each as it is and near its
    stability boundary (``near_boundary``)."""
    h = study.sample_period
    loops = []
    for ctrl in study.controllers:
        if ctrl.kind == "delayed_feedback":
            loops.append((ctrl.name, DelayedFeedback(ctrl.gain, ctrl.delay, h)))
        elif ctrl.kind == "designed" and schedule is not None:
            i = int(np.argmin(np.abs(np.array(study.grid.tp) - 10.0)))
            if schedule.gain[0, i] != 0.0:
                loops.append((f"{ctrl.name} (Tp {study.grid.tp[i]:g} s)", DelayedFeedback(
                    float(schedule.gain[0, i]), float(schedule.delay[0, i]), h)))
    loops += [(f"{name}, near its boundary", near_boundary(study.crane, fb))
              for name, fb in list(loops)]
    return loops


def run_operability(study: OperabilityStudy, folder, scheduler=None, workers: int = 2,
                    chunk_size: int = 64, progress=None, echo=None) -> OperabilityResult:
    """Design the gains, run every lane as a resumable study in ``folder``
    (``cranedrake.study.run_study``), and evaluate (module docstring)."""
    from_start = time.perf_counter()
    say = echo if echo is not None else (lambda message: None)
    fine = spectral_inputs(study, SPECTRAL_POINTS)
    schedule = (design_gains(study, fine)
                if any(c.kind == "designed" for c in study.controllers) else None)
    feedbacks = feedback_table(study, schedule)
    lanes = OperabilityLanes(study, feedbacks)
    say(f"{len(lanes)} runs of {study.horizon:g} s ({study.warmup:g} s warm-up) in "
        f"{folder}/ ...")
    run = run_study(lanes, folder, study.horizon, study.sample_period, chunk_size=chunk_size,
                    scheduler=scheduler, workers=workers, progress=progress,
                    statistics_from=study.warmup)
    stats = run.result.statistics()
    evaluation = evaluate(study, stats)
    companion = linear_companion(study, feedbacks, fine, lanes)
    rec = recovery(study.crane, recovery_loops(study, schedule))
    return OperabilityResult(study=study, evaluation=evaluation, companion=companion,
                             schedule=schedule, recovery=rec, stats=stats, run=run,
                             wall_s=time.perf_counter() - from_start)
