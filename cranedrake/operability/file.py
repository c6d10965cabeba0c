"""Operability study files: the ship, the crane, the sea-state grid, the controllers, the
criteria and the sea-state table of ``cranedrake operability STUDY.yaml``, read strictly as
scenario files are (``cranedrake.files.scenario``: the same schema checks, the same ``crane`` and
``ship`` sections) into an ``operability.OperabilityStudy``. Units are in the key names; a
mistake stops before any run with one line naming the dotted key and what is allowed. Every
key:

    name: tacs_operability             # required: the study's folder and file names
    ship:                              # as in a scenario file
      rao: tacs1_proxy                 # tacs1_proxy | tacs1_bem | s175 | .csv | .nc | hull .yaml
      crane_position_m: null           # [x, y, z] from the CG, ship axes (default: T-ACS crane 2)
      speed_m_s: 0
    crane:                             # as in a scenario file: a preset and overrides
      preset: tacs1
      cable_length_m: 27.13
      damping_per_s: 0.001
    model: planar                      # planar | 3d (the slewing crane, cranedrake.lanes.crane3d)
    crane3d:                           # with model: 3d only
      house_inertia_kg_m2: null        # null: the T-ACS preset's (ASSUMPTION, params.crane3d)
      limits: {slew_rate_rad_s: 0.1}   # the drives' limits (null keys: the preset's)
      wind: null                       # wind on the cargo, as a scenario's crane3d.wind
                                       #   ({mean_speed_m_s: 12, ...}; heading_deg null:
                                       #   along each heading's sea; the gusts' seed the
                                       #   wind's seed plus the sea's)
    slew_deg: 90                       # the boom's slew from the bow toward starboard (90: over
                                       #   the starboard side); the planar crane in that plane
    grid:
      hs_step_m: 0.25                  # Hs = step, 2 step, ... up to hs_max_m
      hs_max_m: 4.0                    # required
      tp_s: {from_s: 5, to_s: 17, step_s: 1}   # required; from_s <= to_s
      headings_deg: [90, 135]          # required, increasing; MSS: 0 following, 90 beam from
                                       #   port, 180 head
      spectrum: jonswap                # jonswap | pierson_moskowitz
      gamma: 3.3
      spreading: null                  # cos-2s exponent; null: long-crested
      components: 200                  # per realisation
      heading_probability: null        # one per heading, summing to 1 (null: uniform)
    start: stationary                  # stationary (each run on its sea's stationary
                                       #   response, lanes.stationary) | rest
    duration_s: 600                    # each run's statistics window ...
    warmup_s: 0                        # ... after this long (a start from rest needs
                                       #   several 1 / mu: 1000 s and more)
    seeds: 3                           # realisations per cell
    sample_period_s: 0.01              # the controllers' h (and the runs' step)
    controllers:                       # required, distinct names
      - {name: uncontrolled, type: none}
      - {name: thesis, type: delayed_feedback, gain: 0.05, delay_s: 2.5}
      - {name: designed, type: designed}    # the gain schedule of design:
      - {name: inertial, type: delayed_feedback, gain: 0.05, delay_s: 2.5,
         cancellation: 1.0, cancel_translation: true}   # the law in inertial coordinates:
      #   w (cancellation) of the measured motion cancelled, the sway (and surge) too;
      #   saturation_aware: true (3d): at the drive's rate limit the cancellation gives way
      # model: 3d also takes slew_gain and slew_delay_s (the out-of-plane law; the designed
      # controller uses its schedule on both planes)
    sensors:                           # optional: what the laws read the ship's motion with
      mru: {output_rate_hz: 100, bandwidth_hz: 10, highpass_period_s: 300,
            angle_noise_deg: 0.03, translation_noise_m: 0.05, seed: 0}   # params.Mru
                                       #   (ASSUMPTION values: a Kongsberg MRU 5 class);
                                       #   null: exact
    design:                            # optional (operability.Design)
      gains: [0.02, 0.04, ...]         # the k searched
      delay_fractions: [0.05, ...]     # the tau / T searched
      min_damping_ratio: 0.05          # of eq 5.6's rightmost root
      cancellations: [1.0]             # the weights w searched (0: ship coordinates)
      cancel_translation: false        # the designed law cancels the sway and surge too
    criteria:
      significant_swing_deg: [2, 5]    # required: one operability figure per threshold
      swing_statistic: significant     # what they bound: significant (2 sigma) | extreme
      max_swing_deg: null              # the largest swing over the exposure (extremes)
      max_excursion_m: null            # cargo from under the tip, l sin(that swing)
      max_tip_heave_m: null            # the crane tip's vertical motion, its velocity and
      max_tip_velocity_m_s: null       #   the cargo's horizontal excursion (inertial), each
      max_cargo_excursion_m: null      #   on its extreme over the exposure
      luff_rate_rad_s: 0.05            # the luff drive's rate limit (3d: its limit, where it
      luff_torque_Nm: null             #   saturates); null: 1.5 x the boom's static moment
      no_strike: true
      exposure_s: 10800                # the extremes' exposure (3 h: ASSUMPTION) ...
      non_exceedance: 0.9              # ... and probability (cranedrake.extremes)
    sea_states: north_atlantic         # north_atlantic | a CSV (seas.sea_tables.from_csv),
                                       #   relative to this file: bins, or a scatter diagram
                                       #   in Hs x Tp or Hs x Tz (converted by the grid's
                                       #   spectrum, sea_tables.tp_over_tz)
    weather_windows:                   # optional (cranedrake.operability.windows)
      series: north_sea_2014           # north_sea_2014 | a CSV: time, hs_m, tp_s or tz_s,
                                       #   direction_deg (compass, from; optional)
      duration_h: 6                    # required: the planned operation period T_POP
      contingency_h: 2                 # T_C; the window needed is T_POP + T_C
      alpha: 1.0                       # OP_WF = alpha OP_LIM (DNV-ST-N001 2.6), or by
      alpha_by_hs: null                #   OP_LIM: {hs_m: [1, 2], alpha: [0.7, 0.8]}
      heading: worst                   # worst | best | fixed (heading_deg) | series
      heading_deg: null                #   (ship_heading_deg: the ship's compass heading)
      ship_heading_deg: null
    transfer:                          # optional (cranedrake.landing.study): landings and
                                       #   lift-offs on a lighter at the grid's headings
      scenario: ../scenarios/tacs_landing_ss3.yaml   # required: a scenario with a landing
                                       #   section (its lighter, hoist, container, routine),
                                       #   relative to this file; its sea turned to each heading
      hs_m: [0.5, 0.875, 1.25, 1.875, 2.5]   # the Hs simulated
      seeds: 8                         # landings per Hs, heading and mode
      modes: [naive, routine, routine_ahc]
      impact_limit_m_s: 0.61           # the criteria (landing.study.TransferCriteria;
      snap_limit: null                 #   null: the DAF of the lifting guidelines)
      window_s: 600
      required: 0.95                   # the share of safe transfers of a landing sea
      swing_limit_deg: null            # the cargo's swing down and up (null: none)
      period_spread: true              # each Hs at three periods for its sea state's Tp
                                       #   spread (a table's tp_min_s-tp_max_s, lognormal,
                                       #   Gauss-Hermite); false: its most probable Tp only

No ``from __future__ import annotations``: ``yaml_load_typed`` reads the field types.
"""

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path

import yaml
from pydrake.common.yaml import yaml_load_typed

from cranedrake import advice, operability
from cranedrake.extremes import DEFAULT_EXPOSURE_S, DEFAULT_NON_EXCEEDANCE
from cranedrake.files.scenario import _crane, _name
from cranedrake.files.scenario_crane3d import build_crane3d, build_wind, crane_slew
from cranedrake.files.scenario_motion import ship_table
from cranedrake.files.scenario_schema import (
    CraneSpec,
    LimitsSpec,
    MruSpec,
    ScenarioError,
    ShipSpec,
    WindSpec,
    _required,
    build_mru,
    check_schema,
)
from cranedrake.files.yaml_strict import StrictYamlError, load_yaml_file
from cranedrake.operability import windows
from cranedrake.params import ParameterError, excerpt
from cranedrake.seas import sea_tables
from cranedrake.seas.spectra import SPECTRA


class StudyFileError(ScenarioError):
    """A malformed study file; the message names the key and what is allowed."""


@dataclass
class TpSpec:
    from_s: float | None = _required("the first peak period [s]")
    to_s: float | None = _required("the last peak period [s]")
    step_s: float = 1.0


@dataclass
class GridSpec:
    hs_step_m: float = 0.25
    hs_max_m: float | None = _required("the largest Hs [m]")
    tp_s: TpSpec | None = _required("a section {from_s, to_s, step_s}")
    headings_deg: list[float] | None = _required("a list of increasing headings [deg]")
    spectrum: str = field(default="jonswap", metadata={"choices": SPECTRA})
    gamma: float = 3.3
    spreading: float | None = None
    components: int = 200
    heading_probability: list[float] | None = None


@dataclass
class ControllerEntry:
    name: str | None = _required("a name")
    type: str | None = field(
        default=None,
        metadata={
            "required": "one of none | delayed_feedback | designed",
            "choices": operability.KINDS,
        },
    )
    gain: float | None = None
    delay_s: float | None = None
    slew_gain: float | None = None
    slew_delay_s: float | None = None
    cancellation: float = 1.0
    cancel_translation: bool = False
    saturation_aware: bool = False


@dataclass
class StudyCrane3dSpec:
    """The crane in three dimensions (``model: 3d``): the house's inertia (null: the
    preset's, ASSUMPTION) and the drives' limits (null keys: the preset's)."""

    house_inertia_kg_m2: float | None = None
    limits: LimitsSpec | None = None
    wind: WindSpec | None = None  # heading_deg null: along each heading's sea


@dataclass
class DesignSpec:
    gains: list[float] | None = None
    delay_fractions: list[float] | None = None
    min_damping_ratio: float = operability.Design.min_damping_ratio
    cancellations: list[float] | None = None
    cancel_translation: bool = False


@dataclass
class StudySensorsSpec:
    mru: MruSpec | None = None


@dataclass
class CriteriaSpec:
    significant_swing_deg: list[float] | None = _required(
        "a list of significant-swing limits [deg], e.g. [2, 5]"
    )
    max_swing_deg: float | None = None
    max_excursion_m: float | None = None
    max_tip_heave_m: float | None = None
    max_tip_velocity_m_s: float | None = None
    max_cargo_excursion_m: float | None = None
    luff_rate_rad_s: float | None = None
    luff_torque_Nm: float | None = None
    no_strike: bool = True
    swing_statistic: str = field(
        default="significant", metadata={"choices": operability.SWING_STATISTICS}
    )
    exposure_s: float = DEFAULT_EXPOSURE_S
    non_exceedance: float = DEFAULT_NON_EXCEEDANCE


@dataclass
class AlphaTableSpec:
    hs_m: list[float] | None = _required("the design limits OP_LIM [m], increasing")
    alpha: list[float] | None = _required("alpha at each, in (0, 1]")


@dataclass
class WindowsSpec:
    series: str | None = _required(
        "north_sea_2014 or a CSV of time, hs_m, tp_s (or tz_s) and optionally direction_deg"
    )
    duration_h: float | None = _required("the planned operation period T_POP [h]")
    contingency_h: float = 0.0
    alpha: float = 1.0
    alpha_by_hs: AlphaTableSpec | None = None
    heading: str = field(default="worst", metadata={"choices": windows.HEADINGS + ("fixed",)})
    heading_deg: float | None = None
    ship_heading_deg: float | None = None


@dataclass
class TransferSpec:
    scenario: str | None = _required("a scenario file with a landing section")
    hs_m: list[float] = field(default_factory=lambda: [0.5, 0.875, 1.25, 1.875, 2.5])
    seeds: int = 8
    modes: list[str] = field(default_factory=lambda: ["naive", "routine", "routine_ahc"])
    impact_limit_m_s: float = 0.61
    snap_limit: float | None = None
    window_s: float = 600.0
    required: float = 0.95
    swing_limit_deg: float | None = None
    period_spread: bool = True


@dataclass
class StudyFile:
    """The schema of a study file (module docstring)."""

    name: str | None = _required("a name (a plain file stem)")
    crane: CraneSpec | None = _required("a crane section")
    grid: GridSpec | None = _required("a grid section")
    controllers: list[ControllerEntry] | None = _required("a list of controllers")
    criteria: CriteriaSpec | None = _required("a criteria section")
    ship: ShipSpec | None = None
    model: str = field(default="planar", metadata={"choices": ("planar", "3d")})
    sensors: StudySensorsSpec | None = None
    crane3d: StudyCrane3dSpec | None = None
    slew_deg: float = 90.0
    start: str = field(default="stationary", metadata={"choices": operability.STARTS})
    duration_s: float = 600.0
    warmup_s: float = 0.0
    seeds: int = 3
    sample_period_s: float = 0.01
    design: DesignSpec | None = None
    sea_states: str = "north_atlantic"
    weather_windows: WindowsSpec | None = None
    transfer: TransferSpec | None = None


def _transfer(spec: TransferSpec | None, folder: Path):
    """The study's transfer section as a ``landing.study.TransferStudy`` (None without one)."""
    if spec is None:
        return None
    from cranedrake.files.scenario import load_scenario
    from cranedrake.landing.study import TransferCriteria, TransferStudy

    path = folder / spec.scenario
    try:
        scenario = load_scenario(path)
    except (OSError, ValueError) as exc:
        raise StudyFileError(f"transfer.scenario: {spec.scenario}: {exc}") from None
    if scenario.landing is None:
        raise StudyFileError(
            f"transfer.scenario: {spec.scenario} has no landing section (a landing scenario: "
            "scenarios/tacs_landing_ss3.yaml)"
        )
    keys = {"impact_limit": "impact_limit_m_s", "hs": "hs_m"}
    try:
        criteria = TransferCriteria(
            spec.impact_limit_m_s, spec.snap_limit, spec.window_s, spec.required,
            spec.swing_limit_deg,
        )  # fmt: skip
        return TransferStudy(
            scenario.landing, tuple(spec.hs_m), spec.seeds, tuple(spec.modes), criteria,
            spec.period_spread,
        )  # fmt: skip
    except ParameterError as exc:
        raise StudyFileError(f"transfer.{keys.get(exc.field, exc.field)}: {exc}") from None


def _keyed(key: str, call):
    """``call()``, a ``ParameterError`` reported under the file's ``key``."""
    try:
        return call()
    except ParameterError as exc:
        raise StudyFileError(f"{key}: {exc}") from None


def _grid(spec: GridSpec) -> operability.Grid:
    tp = spec.tp_s
    if not (math.isfinite(tp.step_s) and tp.step_s > 0):
        raise StudyFileError(f"grid.tp_s.step_s: must be > 0 [s]; got {excerpt(tp.step_s)}")
    if not tp.to_s >= tp.from_s:
        raise StudyFileError(f"grid.tp_s: to_s ({tp.to_s:g} s) must be >= from_s ({tp.from_s:g} s)")
    count = int(math.floor((tp.to_s - tp.from_s) / tp.step_s + 1e-9)) + 1
    if count > 200:
        raise StudyFileError(f"grid.tp_s: at most 200 periods; got {count}")
    tps = tuple(round(tp.from_s + i * tp.step_s, 10) for i in range(count))
    hs = _keyed("grid", lambda: operability.hs_steps(spec.hs_step_m, spec.hs_max_m))
    if len(hs) > 400:
        raise StudyFileError(f"grid.hs_max_m: at most 400 Hs steps; got {len(hs)}")
    heads = spec.headings_deg
    if not heads or any(b <= a for a, b in zip(heads, heads[1:])):
        raise StudyFileError(
            f"grid.headings_deg: must be a non-empty list of strictly "
            f"increasing headings [deg]; got {excerpt(heads)}"
        )
    try:
        return operability.Grid(
            hs=hs,
            tp=tps,
            headings=tuple(math.radians(h) for h in heads),
            spectrum=spec.spectrum,
            gamma=spec.gamma,
            spreading=spec.spreading,
            components=spec.components,
            heading_probability=spec.heading_probability,
        )
    except ParameterError as exc:
        key = {
            "hs": "grid.hs_max_m",
            "tp": "grid.tp_s",
            "gamma": "grid.gamma",
            "spreading": "grid.spreading",
            "components": "grid.components",
        }.get(exc.field, "grid")
        raise StudyFileError(f"{key}: {exc}") from None


def _criteria(spec: CriteriaSpec) -> operability.Criteria:
    def rad(v):
        return None if v is None else math.radians(v)

    sig = spec.significant_swing_deg
    return _keyed(
        "criteria",
        lambda: operability.Criteria(
            significant_swing=tuple(math.radians(v) for v in sig),
            max_swing=rad(spec.max_swing_deg),
            max_excursion=spec.max_excursion_m,
            max_tip_heave=spec.max_tip_heave_m,
            max_tip_velocity=spec.max_tip_velocity_m_s,
            max_cargo_excursion=spec.max_cargo_excursion_m,
            luff_rate=spec.luff_rate_rad_s,
            luff_torque=spec.luff_torque_Nm,
            no_strike=spec.no_strike,
            swing_statistic=spec.swing_statistic,
            exposure=spec.exposure_s,
            non_exceedance=spec.non_exceedance,
        ),
    )


def _sea_table(name: str, folder: Path, grid: GridSpec) -> sea_tables.SeaStateTable:
    if name == "thesis_table_1_1":
        raise StudyFileError(
            "sea_states: thesis_table_1_1 gives no occurrences, so no percent "
            "operability; use north_atlantic or a CSV table (the report "
            "names the thesis's sea states anyway)"
        )
    if name in sea_tables.BUILTIN:
        return sea_tables.BUILTIN[name]()
    try:
        return sea_tables.from_csv(folder / name, grid.spectrum, grid.gamma)
    except ValueError as exc:
        raise StudyFileError(
            f"sea_states: expected north_atlantic or a CSV table (relative to "
            f"the study file's folder); {exc}"
        ) from None


def _weather_windows(spec: WindowsSpec | None, folder: Path, grid: GridSpec):
    if spec is None:
        return None
    key = "weather_windows"
    if spec.heading == "fixed" and spec.heading_deg is None:
        raise StudyFileError(f"{key}.heading_deg: heading fixed needs heading_deg [deg] (MSS)")
    if spec.heading != "fixed" and spec.heading_deg is not None:
        raise StudyFileError(f"{key}.heading_deg: only with heading: fixed")
    table = spec.alpha_by_hs
    if table is not None and spec.alpha != 1.0:
        raise StudyFileError(f"{key}: alpha or alpha_by_hs, not both")
    if table is not None and len(table.hs_m) != len(table.alpha):
        raise StudyFileError(f"{key}.alpha_by_hs: hs_m and alpha of the same length")
    try:
        if spec.series in windows.BUILTIN:
            series = windows.BUILTIN[spec.series](grid.spectrum, grid.gamma)
        else:
            series = windows.series_from_csv(folder / spec.series, grid.spectrum, grid.gamma)
    except ValueError as exc:
        raise StudyFileError(
            f"{key}.series: expected {' | '.join(windows.BUILTIN)} or a CSV series (relative "
            f"to the study file's folder); {exc}"
        ) from None
    heading = spec.heading_deg if spec.heading == "fixed" else spec.heading
    operation = _keyed(
        key,
        lambda: windows.Operation(
            duration_h=spec.duration_h,
            contingency_h=spec.contingency_h,
            alpha=spec.alpha if table is None else tuple(zip(table.hs_m, table.alpha)),
            heading=heading,
            ship_heading_deg=spec.ship_heading_deg,
        ),
    )
    return windows.WeatherWindows(series, operation)


def _mru(spec: StudySensorsSpec | None):
    """The study's motion reference unit (``sensors.mru``; None: the laws read the motion
    exactly)."""
    if spec is None:
        return None
    try:
        return build_mru(spec.mru)
    except ScenarioError as exc:
        raise StudyFileError(str(exc)) from None


def build_study(spec: StudyFile, source: str = "") -> operability.OperabilityStudy:
    folder = Path(source).parent if source else Path(".")
    name = _name(spec.name)
    crane = _crane(spec.crane)
    ship = ShipSpec() if spec.ship is None else spec.ship
    table, position = ship_table(ship, spec.crane.preset, folder)
    grid = _grid(spec.grid)
    controllers = []
    for i, c in enumerate(spec.controllers):
        where = f"controllers[{i}]"
        if c.type == "delayed_feedback" and (c.gain is None or c.delay_s is None):
            raise StudyFileError(f"{where}: type delayed_feedback needs gain and delay_s")
        if c.type != "delayed_feedback" and (c.gain is not None or c.delay_s is not None):
            raise StudyFileError(
                f"{where}: gain and delay_s belong to type delayed_feedback (this one is {c.type})"
            )
        if spec.model != "3d" and (c.slew_gain is not None or c.slew_delay_s is not None):
            raise StudyFileError(
                f"{where}: slew_gain and slew_delay_s are for the crane in "
                "three dimensions (model: 3d)"
            )
        controllers.append(
            _keyed(
                where,
                lambda c=c: operability.Controller(
                    c.name,
                    c.type,
                    c.gain,
                    c.delay_s,
                    c.slew_gain,
                    c.slew_delay_s,
                    c.cancellation,
                    c.cancel_translation,
                    c.saturation_aware,
                ),
            )
        )
    if not controllers:
        raise StudyFileError("controllers: at least one controller")
    d = spec.design or DesignSpec()
    defaults = operability.Design()
    design = _keyed(
        "design",
        lambda: operability.Design(
            gains=tuple(d.gains) if d.gains is not None else defaults.gains,
            delay_fractions=(
                tuple(d.delay_fractions)
                if d.delay_fractions is not None
                else defaults.delay_fractions
            ),
            min_damping_ratio=d.min_damping_ratio,
            cancellations=(
                tuple(d.cancellations) if d.cancellations is not None else defaults.cancellations
            ),
            cancel_translation=d.cancel_translation,
        ),
    )
    if not math.isfinite(spec.slew_deg):
        raise StudyFileError(f"slew_deg: must be finite; got {excerpt(spec.slew_deg)}")
    crane3d = wind = None
    if spec.model == "3d":
        # slew_deg in the files' one convention (from the bow toward starboard), the 3-D
        # crane's from outboard (``scenario_crane3d.crane_slew``)
        sigma = crane_slew(spec.slew_deg)
        c3 = spec.crane3d or StudyCrane3dSpec()
        limits = c3.limits or LimitsSpec()
        cr = spec.criteria
        if cr.luff_rate_rad_s is not None or cr.luff_torque_Nm is not None:
            # One meaning for the limit: the luff drive's (it saturates there).
            limits = LimitsSpec(
                limits.unlimited,
                cr.luff_rate_rad_s or limits.luff_rate_rad_s,
                cr.luff_torque_Nm or limits.luff_torque_Nm,
                limits.slew_rate_rad_s,
                limits.slew_torque_Nm,
            )
        crane3d = build_crane3d(crane, c3.house_inertia_kg_m2, sigma, limits, "crane3d")
        if c3.wind is not None:
            drag, wind = build_wind(c3.wind, None, "crane3d.wind")
            crane3d = dataclasses.replace(crane3d, drag=drag)
    elif spec.crane3d is not None:
        raise StudyFileError("crane3d: only with model: 3d")
    keys = {
        "seeds": "seeds",
        "duration_s": "duration_s",
        "warmup_s": "warmup_s",
        "sample_period h": "sample_period_s",
        "sample_period": "sample_period_s",
        "crane_position": "ship.crane_position_m",
    }
    try:
        study = operability.OperabilityStudy(
            name=name,
            crane=crane,
            rao=table,
            crane_position=position,
            grid=grid,
            controllers=tuple(controllers),
            criteria=_criteria(spec.criteria),
            sea_table=_sea_table(spec.sea_states, folder, spec.grid),
            speed=ship.speed_m_s,
            slew=math.radians(spec.slew_deg),
            start=spec.start,
            duration=spec.duration_s,
            warmup=spec.warmup_s,
            seeds=spec.seeds,
            sample_period=spec.sample_period_s,
            design=design,
            scale_table=sea_tables.thesis_table_1_1(),
            crane3d=crane3d,
            wind=wind,
            wind_along_sea=wind is not None and c3.wind.heading_deg is None,
            weather_windows=_weather_windows(spec.weather_windows, folder, spec.grid),
            transfer=_transfer(spec.transfer, folder),
            mru=_mru(spec.sensors),
        )
    except ParameterError as exc:
        key = keys.get(exc.field, exc.field)
        if exc.field in ("heading", "ship_heading_deg"):
            key = f"weather_windows.{exc.field}"
        raise StudyFileError(f"{key}: {exc}") from None
    advice.warn(advice.study(study))  # runs, but probably not as meant (cranedrake.advice)
    return study


def parse_study(data, source: str = "") -> operability.OperabilityStudy:
    """An ``OperabilityStudy`` from parsed YAML (a dict); raises ``StudyFileError``."""
    try:
        check_schema(data, StudyFile)
    except ScenarioError as exc:
        raise StudyFileError(str(exc).replace("scenario:", "study:", 1)) from None
    try:
        spec = yaml_load_typed(schema=StudyFile, data=yaml.safe_dump(data))
    except (RuntimeError, ValueError, TypeError) as exc:
        raise StudyFileError(f"study: {exc}") from None
    return build_study(spec, source)


def load_study(path) -> operability.OperabilityStudy:
    """Read and check a study file; one ``StudyFileError`` line starting with its path."""
    try:
        return parse_study(load_yaml_file(path), str(path))
    except (StudyFileError, StrictYamlError) as exc:
        raise StudyFileError(f"{path}: {exc}") from None
    except ValueError as exc:
        raise StudyFileError(f"{path}: {exc}") from None
