"""The scenario file's schema: the dataclasses Drake's ``yaml_load_typed`` reads a scenario
into (``ScenarioFile`` and its sections), and the strict check of a file's keys and types
against them (``check_schema``), which names the field and what is allowed. Every key is listed
in ``cranedrake.files.scenario``'s docstring and in the documentation's scenario reference,
generated from these dataclasses.
"""

import contextlib
import dataclasses
import math
import typing
from dataclasses import dataclass, field

from cranedrake import params, seas
from cranedrake.builders import BoomDrive
from cranedrake.files.record import CSV_PERIOD
from cranedrake.params import excerpt
from cranedrake.params import landing as landing_params


class ScenarioError(ValueError):
    """A malformed scenario file; the message names the field and what is allowed."""


def _required(allowed: str, choices: tuple[str, ...] | None = None):
    """A schema field the file must give (``allowed`` says what it may be)."""
    return field(default=None, metadata={"required": allowed, "choices": choices})


def _choice(choices: tuple[str, ...], default=None):
    return field(default=default, metadata={"choices": choices})


# ---------------------------------------------------------------------------------------
# The file's schema (what yaml_load_typed reads into)
# ---------------------------------------------------------------------------------------

PRESETS = {"tacs1": params.tacs1, "scale_model": params.scale_model}


@dataclass
class CraneSpec:
    preset: str | None = _required("one of tacs1 | scale_model", tuple(PRESETS))
    cable_length_m: float | None = None
    damping_per_s: float | None = None
    cargo_mass_kg: float | None = None
    luff_angle_deg: float | None = None
    boom_mass_kg: float | None = None
    pid_pole_over_omega0: float | None = None


@dataclass
class AngleHarmonicSpec:
    amplitude_deg: float | None = _required("an amplitude [deg]")
    frequency_hz: float | None = _required("a frequency [Hz]")
    phase_deg: float = 0.0


@dataclass
class LengthHarmonicSpec:
    amplitude_m: float | None = _required("an amplitude [m]")
    frequency_hz: float | None = _required("a frequency [Hz]")
    phase_deg: float = 0.0


@dataclass
class ResonantSpec:
    detuning: float = 0.0


@dataclass
class SeaSpec:
    resonant: ResonantSpec | None = None
    roll: AngleHarmonicSpec | None = None
    pitch: AngleHarmonicSpec | None = None
    heave: LengthHarmonicSpec | None = None
    sway: LengthHarmonicSpec | None = None
    # A sea state (seas.SeaState; its defaults are the dataclass's):
    spectrum: str | None = _choice(seas.spectra.SPECTRA)
    hs_m: float | None = None
    tp_s: float | None = None
    gamma: float = seas.SeaState.gamma
    heading_deg: float = math.degrees(seas.SeaState.heading)
    spreading: float | None = None
    seed: int = seas.SeaState.seed
    components: int = seas.SeaState.components
    # Or a measured record (seas.measured), relative to the scenario file's folder:
    motion_file: str | None = None


@dataclass
class ShipSpec:
    """The ship in a sea state: its RAOs (built-in: tacs1_proxy, tacs1_bem, s175; or a CSV or
    NetCDF table, or a hull file whose RAOs are computed once and cached, relative to the
    scenario's folder), the crane's pedestal [x, y, z] from the centre of gravity in the ship's
    axes [m] (default: the preset's, T-ACS crane 2) and the ship's speed [m/s]."""

    rao: str = "tacs1_proxy"
    crane_position_m: list[float] | None = None
    speed_m_s: float = 0.0


_OBSERVER = params.CableObserver(roll_frequency=1.0, roll_rms=0.01)


@dataclass
class ObserverSpec:
    """The cable-angle observer of the scale experiment (``params.CableObserver``): its wave
    filter's roll frequency and RMS (null: the scenario's own harmonic roll, its frequency and
    amplitude / sqrt 2), its damping and the two model errors (each its ASSUMPTION default)."""

    roll_frequency_hz: float | None = None
    roll_rms_deg: float | None = None
    roll_damping: float = _OBSERVER.roll_damping
    cargo_accel_psd: float = _OBSERVER.cargo_accel_psd
    boom_accel_psd: float = _OBSERVER.boom_accel_psd


@dataclass
class ControllerSpec:
    type: str | None = _required("one of none | delayed_feedback", ("none", "delayed_feedback"))
    gain: float | None = None
    delay_s: float | None = None
    sample_period_s: float = params.DelayedFeedback.sample_period
    cancellation: float = params.DelayedFeedback.cancellation
    cancel_translation: bool = params.DelayedFeedback.cancel_translation
    # the scale experiment's law on a Kalman filter's estimates ({}: its defaults)
    observer: ObserverSpec | None = None


_MRU = params.Mru()


@dataclass
class MruSpec:
    """The ship's motion reference unit (``params.Mru``; each value its ASSUMPTION default)."""

    output_rate_hz: float = _MRU.output_rate
    bandwidth_hz: float = _MRU.bandwidth
    highpass_period_s: float = _MRU.highpass_period
    highpass_damping: float = _MRU.highpass_damping
    angle_noise_deg: float = math.degrees(_MRU.angle_noise)
    translation_noise_m: float = _MRU.translation_noise
    angle_bias_deg: float = math.degrees(_MRU.angle_bias)
    translation_bias_m: float = _MRU.translation_bias
    noise_correlation_s: float = _MRU.noise_correlation_time
    seed: int = _MRU.seed


#: MruSpec's keys of ``params.Mru``'s fields (the error messages name the key).
MRU_KEYS = {
    "output_rate": "output_rate_hz",
    "bandwidth": "bandwidth_hz",
    "highpass_period": "highpass_period_s",
    "highpass_damping": "highpass_damping",
    "angle_noise": "angle_noise_deg",
    "translation_noise": "translation_noise_m",
    "angle_bias": "angle_bias_deg",
    "translation_bias": "translation_bias_m",
    "noise_correlation_time": "noise_correlation_s",
    "seed": "seed",
}


def build_mru(spec: MruSpec | None, path: str = "sensors.mru") -> params.Mru | None:
    """The ``params.Mru`` of a file's ``sensors.mru`` section (None: none, the motion exact)."""
    if spec is None:
        return None
    with _section(path, spec, MRU_KEYS):
        return params.Mru(
            output_rate=spec.output_rate_hz,
            bandwidth=spec.bandwidth_hz,
            highpass_period=spec.highpass_period_s,
            highpass_damping=spec.highpass_damping,
            angle_noise=math.radians(spec.angle_noise_deg),
            translation_noise=spec.translation_noise_m,
            angle_bias=math.radians(spec.angle_bias_deg),
            translation_bias=spec.translation_bias_m,
            noise_correlation_time=spec.noise_correlation_s,
            seed=spec.seed,
        )


@dataclass
class SensorsSpec:
    tilt_sample_rate_hz: float | None = params.Sensors.tilt_sample_rate
    encoder_counts_per_rev: float | None = 2 * math.pi / params.Sensors.encoder_resolution
    friction_Nm: float = params.Sensors.friction
    tilt_lag_s: float | None = None
    tilt_noise_deg: float | None = None
    noise_seed: int = 0
    breakaway_Nm: float | None = None
    # the crane ship's motion reference unit, for a crane on its ship (platform: false)
    mru: MruSpec | None = None


@dataclass
class MoveSpec:
    """One operator move: start and duration [s] and the target (its key names the axis's
    unit: ``slew_deg`` for a slew, from the bow toward starboard as the scenario's ``slew_deg``,
    ``radius_m`` for a luff, ``cable_length_m`` for a hoist; a slew's old ``target_deg``, from
    outboard toward the bow, still loads, with a note)."""

    start_s: float | None = _required("a start time [s]")
    duration_s: float | None = _required("a duration [s]")
    slew_deg: float | None = None  # a slew's target, from the bow toward starboard
    target_deg: float | None = None  # the old key: from outboard toward the bow (a note)
    radius_m: float | None = None
    cable_length_m: float | None = None


@dataclass
class OperatorSpec:
    slew: list[MoveSpec] = field(default_factory=list)
    luff: list[MoveSpec] = field(default_factory=list)
    hoist: list[MoveSpec] = field(default_factory=list)


@dataclass
class LimitsSpec:
    """Drive limits; null keeps the preset's (``params.crane3d``), a key ``unlimited: true``
    removes them all."""

    unlimited: bool = False
    luff_rate_rad_s: float | None = None
    luff_torque_Nm: float | None = None
    slew_rate_rad_s: float | None = None
    slew_torque_Nm: float | None = None


@dataclass
class SlewControllerSpec:
    gain: float | None = _required("a slew gain k_s, |k_s| < 1")
    delay_s: float | None = _required("a delay tau_s [s]")


_WIND = params.wind.Wind(10.0)


@dataclass
class WindSpec:
    """The wind on the 3-D crane's cargo (``params.wind``, ``seas.wind``)."""

    mean_speed_m_s: float | None = _required("the one-hour mean wind speed at 10 m [m/s]")
    heading_deg: float | None = None  # blowing toward, as the sea's heading_deg; null: the sea's
    height_m: float = _WIND.height
    spectrum: str = _choice(params.wind.SPECTRA, _WIND.spectrum)
    components: int = _WIND.components
    seed: int | None = None  # null: the sea's seed
    drag_coefficient: float = params.wind.BOX_DRAG_COEFFICIENT
    drag_areas_m2: list[float] | None = (
        None  # [radial, tangential, vertical] C_D A; null: the box's
    )


@dataclass
class Crane3dSpec:
    """The crane in three dimensions (``params.Crane3d``): the preset crane slewing."""

    slew_angle_deg: float | None = None  # the old key, from outboard toward the bow (a note)
    house_inertia_kg_m2: float | None = None
    limits: LimitsSpec | None = None
    slew_controller: SlewControllerSpec | None = None
    operator: OperatorSpec | None = None
    initial_out_of_plane_angle_deg: float = 0.0
    wind: WindSpec | None = None


@dataclass
class Outputs:
    """Which of a run's files to write (the file's ``outputs`` section, and the scenario's)."""

    csv: bool = True
    csv_period_s: float = CSV_PERIOD  # the CSV's output period [s]; the NPZ keeps every sample
    npz: bool = True
    figures: bool = True
    animation: bool = False  # a Meshcat animation, <name>_animation.html (crane runs)


_CONTAINER = landing_params.Container()
_HOIST = landing_params.Hoist()
_ROUTINE = landing_params.LandingRoutine()


@dataclass
class LighterSpec:
    """The lighter moored alongside (``landing.lighter``)."""

    rao: str | None = _required("the lighter's RAO table (a builtin, .csv, .nc or hull .yaml)")
    beam_m: float = 21.95  # the package's lighter barge, 72 ft (data/hulls/lighter_barge.yaml)
    gap_m: float = 2.0  # between the two hulls' sides (ASSUMPTION: fendered alongside)
    deck_height_m: float = 1.88  # its deck above its centre of gravity (barge: depth - KG)


@dataclass
class ContainerSpec:
    length_m: float = _CONTAINER.length
    width_m: float = _CONTAINER.width
    height_m: float = _CONTAINER.height
    mass_kg: float | None = None  # null: the crane's cargo mass
    corner_stiffness_N_m: float = _CONTAINER.corner_stiffness
    corner_dissipation_s_m: float = _CONTAINER.corner_dissipation
    friction: float = _CONTAINER.friction


@dataclass
class HoistSpec:
    ea_N: float = _HOIST.ea
    damping_ratio: float = _HOIST.damping_ratio
    winch_speed_m_s: float = _HOIST.winch_speed
    winch_acceleration_m_s2: float = _HOIST.winch_acceleration
    winch_gain_per_s: float = _HOIST.winch_gain


@dataclass
class RoutineSpec:
    mode: str = _choice(landing_params.MODES, _ROUTINE.mode)
    hover_height_m: float = _ROUTINE.hover_height
    descent_speed_m_s: float = _ROUTINE.descent_speed
    slack_m: float = _ROUTINE.slack
    period_s: float = _ROUTINE.period
    predictor_period_s: float = _ROUTINE.predictor_period
    predictor_order: int = _ROUTINE.predictor_order
    window_s: float = _ROUTINE.window_s
    max_wait_s: float = _ROUTINE.max_wait_s
    go_margin_m_s: float = _ROUTINE.go_margin
    lookahead_s: float = _ROUTINE.lookahead_s
    lift_off: bool = _ROUTINE.lift_off
    dwell_s: float = _ROUTINE.dwell_s
    lift_speed_m_s: float = _ROUTINE.lift_speed
    measured_before: bool = _ROUTINE.measured_before


@dataclass
class LuffDriveSpec:
    """The luff drive under a landing's swing law (``params.landing.LandingSwing``; read
    where the scenario has a ``controller``)."""

    rate_rad_s: float = 0.05  # params.crane3d.TACS_LUFF_RATE
    servo_gain_per_s: float = landing_params.LUFF_SERVO_GAIN


@dataclass
class LandingSpec:
    """A landing on a lighter (``cranedrake.builders.landing``): with a sea state only; with
    a ``controller``, its law damps the swing on the luff while lowering."""

    lighter: LighterSpec | None = _required("a lighter section (its rao at least)")
    start_height_m: float = 8.0  # the cargo's bottom above the deck at the start
    container: ContainerSpec = field(default_factory=ContainerSpec)
    hoist: HoistSpec = field(default_factory=HoistSpec)
    routine: RoutineSpec = field(default_factory=RoutineSpec)
    luff_drive: LuffDriveSpec = field(default_factory=LuffDriveSpec)
    scale_delay_with_period: bool = False  # the law's delay follows the rope's period
    wind: WindSpec | None = None  # the wind on the container (its areas by default)


@dataclass
class RealtimeSpec:
    """The controller as a real-time program (``cranedrake controller``, ``plant-sim``,
    ``hil``; ``realtime.supervisor``): the bus, the periods and the safety layer."""

    lcm_url: str = "memq://"  # memq:// (this process) or your network's udpm:// URL
    sensor_period_s: float = 0.005
    command_period_s: float | None = None  # null: the controller's sample period
    watchdog_periods: int = 4
    ramp_s: float | None = None  # null: the pendulum's period
    luff_min_deg: float = 5.0
    luff_max_deg: float = 85.0
    luff_rate_rad_s: float | None = None  # null: the T-ACS drive's 0.05 rad/s
    luff_torque_Nm: float | None = None  # null: 1.5 times the static luff moment
    slew_rate_rad_s: float | None = None  # 3-D crane: null: its slew drive's (crane3d)
    slew_torque_Nm: float | None = None  # 3-D crane: null: its slew drive's (crane3d)


@dataclass
class ScenarioFile:
    """The schema of a scenario file (see the module docstring)."""

    name: str | None = _required("a name (a plain file stem)")
    crane: CraneSpec | None = _required("a crane section")
    sea: SeaSpec | None = _required("a sea section")
    ship: ShipSpec | None = None
    controller: ControllerSpec | None = None
    boom: str | None = _choice(tuple(d.value for d in BoomDrive))
    platform: bool = False
    sensors: SensorsSpec | None = None
    slew_deg: float | None = None  # the boom's slew from the bow toward starboard (default 90)
    horizon_s: float | None = _required("a horizon [s]")
    statistics_from_s: float | None = None
    initial_cable_angle_deg: float = 0.0
    crane3d: Crane3dSpec | None = None
    landing: LandingSpec | None = None
    realtime: RealtimeSpec | None = None
    outputs: Outputs = field(default_factory=Outputs)


# ---------------------------------------------------------------------------------------
# Loading
# ---------------------------------------------------------------------------------------


def _join(path: str, key) -> str:
    return f"{path}.{key}" if path else str(key)


def _kind(hint):
    """(the type inside Optional[...], whether None is allowed)."""
    args = typing.get_args(hint)
    if type(None) in args:
        inner = [a for a in args if a is not type(None)]
        return inner[0], True
    return hint, False


_KINDS = {
    float: "a number",
    int: "a whole number",
    bool: "true or false",
    str: "a text",
    list: "a list of numbers",
}


def _is_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def check_schema(data, schema, path: str = "") -> None:
    """Check the parsed YAML ``data`` against a schema dataclass before Drake's
    ``yaml_load_typed`` reads it, so that every message names the dotted field: unknown keys,
    wrong kinds (a text for a number, a list for a section), missing required fields, choices."""
    if not isinstance(data, dict):
        raise ScenarioError(
            f"{path or 'scenario'}: must be a mapping of keys to values; got "
            f"{type(data).__name__} {excerpt(data)}"
        )
    fields = {f.name: f for f in dataclasses.fields(schema)}
    hints = typing.get_type_hints(schema)
    for key in data:
        if key not in fields:
            raise ScenarioError(
                f"{_join(path, key)}: unknown key; allowed here: {', '.join(fields)}"
            )
    for name, f in fields.items():
        where = _join(path, name)
        kind, nullable = _kind(hints[name])
        value = data.get(name)
        if value is None:
            if f.metadata.get("required"):
                raise ScenarioError(f"{where}: missing; expected {f.metadata['required']}")
            if name in data and not nullable:
                raise ScenarioError(f"{where}: expected {_KINDS.get(kind, 'a section')}; got null")
            continue
        if dataclasses.is_dataclass(kind):
            check_schema(value, kind, where)
            continue
        item = (typing.get_args(kind) or (None,))[0]
        if typing.get_origin(kind) is list and dataclasses.is_dataclass(item):  # sections
            if not isinstance(value, list):
                raise ScenarioError(f"{where}: expected a list of sections; got {excerpt(value)}")
            for i, entry in enumerate(value):
                check_schema(entry, item, f"{where}[{i}]")
            continue
        kind = typing.get_origin(kind) or kind
        if kind is list and item is str:  # a list of names
            if not (isinstance(value, list) and all(isinstance(v, str) for v in value)):
                raise ScenarioError(f"{where}: expected a list of texts; got {excerpt(value)}")
            continue
        ok = {
            float: _is_number(value),
            int: isinstance(value, int) and not isinstance(value, bool),
            bool: isinstance(value, bool),
            str: isinstance(value, str),
            list: isinstance(value, list) and all(_is_number(v) for v in value),
        }[kind]
        if not ok:
            raise ScenarioError(f"{where}: expected {_KINDS[kind]}; got {excerpt(value)}")
        choices = f.metadata.get("choices")
        if choices and value not in choices:
            raise ScenarioError(
                f"{where}: expected one of {' | '.join(choices)}; got {excerpt(value)}"
            )


@contextlib.contextmanager
def _section(path: str, spec, keys: dict[str, str]):
    """Report a parameter dataclass's ``ParameterError`` under the file's key: ``keys`` maps
    the dataclass's field to the key in the section ``spec`` at ``path``."""
    try:
        yield
    except params.ParameterError as exc:
        key = keys.get(exc.field)
        if key is None:
            raise ScenarioError(f"{path}: {exc}") from None
        value = spec
        for part in key.split("."):  # a key of a nested section: crane3d.initial_...
            value = getattr(value, part, None)
        raise ScenarioError(f"{_join(path, key)} = {excerpt(value)}: {exc}") from None
