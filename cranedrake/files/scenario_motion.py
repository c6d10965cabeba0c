"""A scenario's ship motion (``files.scenario`` builds the rest): the thesis's harmonics, a sea
state on a ship's RAO table at the crane's station, or a measured record, from the file's
``sea`` and ``ship`` sections.
"""

import math
from pathlib import Path

from cranedrake import params, seas
from cranedrake.files.scenario_schema import (
    ScenarioError,
    SeaSpec,
    ShipSpec,
    _section,
)
from cranedrake.params import excerpt
from cranedrake.seas.rao import check_coverage
from cranedrake.seas.ship_motion import STARBOARD, crane_motion
from cranedrake.units import deg


def _sea_state(
    spec: SeaSpec,
    ship: ShipSpec | None,
    crane: params.Crane,
    preset: str,
    folder: Path,
    slew_deg: float | None = None,
):
    """A realised sea state at the crane (``seas.ship_motion.crane_motion``), in the plane of
    the crane slewed to ``slew_deg`` (from the bow toward starboard; None: over the starboard
    side, the frame a 3-D crane slews in)."""
    for key in ("hs_m", "tp_s"):
        if getattr(spec, key) is None:
            raise ScenarioError(f"sea.{key}: missing; a sea state needs hs_m and tp_s")
    with _section(
        "sea",
        spec,
        {
            "hs": "hs_m",
            "tp": "tp_s",
            "gamma": "gamma",
            "heading": "heading_deg",
            "spreading": "spreading",
            "seed": "seed",
            "components": "components",
            "spectrum": "spectrum",
        },
    ):
        sea = seas.SeaState(
            hs=spec.hs_m,
            tp=spec.tp_s,
            spectrum=spec.spectrum or "jonswap",
            gamma=spec.gamma,
            heading=math.radians(spec.heading_deg),
            spreading=spec.spreading,
            seed=spec.seed,
            components=spec.components,
        )
    ship = ShipSpec() if ship is None else ship
    table, position = ship_table(ship, preset, folder)
    with _section("sea", spec, {"tp": "tp_s", "heading": "heading_deg"}):
        # the study's rule: refused, not extrapolated (``seas.rao.check_coverage``)
        check_coverage(table, sea.frequency_band()[0], sea.tp, sea.heading)
    with _section("ship", ship, {"speed": "speed_m_s"}):
        slew = STARBOARD if slew_deg is None else math.radians(slew_deg)
        return crane_motion(sea, table, position, ship.speed_m_s, slew), (sea, table)


def rao_table(value: str, folder: Path, speed: float = 0.0):
    """The RAO table a ship key names: a built-in table (``seas.rao.builtin``), a CSV table
    (``seas.rao_csv.from_csv``), a NetCDF table (``seas.rao_netcdf.from_netcdf``) or a hull
    file (``.yaml``: ``hull.rao_table_of``, computed once and cached), relative to
    ``folder``. ``speed`` selects the S175's tabulated speed; the other tables are at zero
    speed, the encounter frequency applied where the waves are realised."""
    if value in seas.rao.BUILTIN:
        return seas.builtin(value, speed)
    path = folder / value
    suffix = path.suffix.lower()
    if suffix in (".yaml", ".yml"):
        from cranedrake import hull

        return hull.rao_table_of(path)
    if suffix == ".nc":
        from cranedrake.seas.rao_netcdf import from_netcdf

        return from_netcdf(path)
    return seas.from_csv(path)


def ship_table(ship: ShipSpec, preset: str, folder: Path):
    """(the RAO table, the crane's pedestal position) of a ``ship`` section (the default
    position: the preset's, T-ACS crane 2, scaled for the scale model)."""
    position = ship.crane_position_m
    if position is None:
        position = params.TACS_CRANE2_POSITION
        if preset == "scale_model":
            position = tuple(p / params.SCALE for p in position)
    elif len(position) != 3:
        raise ScenarioError(
            f"ship.crane_position_m: expected [x, y, z] in metres; got {excerpt(position)}"
        )
    try:
        table = rao_table(ship.rao, folder, ship.speed_m_s)
    except params.ParameterError as exc:
        raise ScenarioError(f"ship.speed_m_s = {excerpt(ship.speed_m_s)}: {exc}") from None
    except ValueError as exc:
        raise ScenarioError(
            f"ship.rao: expected {' | '.join(seas.rao.BUILTIN)}, a CSV or NetCDF table or a "
            f"hull file (relative to the file's folder); {exc}"
        ) from None
    return table, tuple(position)


def is_sea_state(spec: SeaSpec) -> bool:
    """Whether a ``sea`` section describes a sea state (any of its spectrum, hs_m, tp_s)."""
    return spec.spectrum is not None or spec.hs_m is not None or spec.tp_s is not None


def _motion(
    spec: SeaSpec,
    crane: params.Crane,
    preset: str,
    ship: ShipSpec | None = None,
    folder: Path = Path("."),
    slew_deg: float | None = None,
):
    """The ship's motion: the thesis's sinusoids (``params.ShipMotion``), a realised sea state
    at the crane (``seas.MotionComponents``) or a measured record (``seas.MeasuredMotion``);
    with the sea state and its RAO table, (motion, (sea, table)), else (motion, None)."""
    harmonics = {n: getattr(spec, n) for n in ("roll", "pitch", "heave", "sway")}
    spectral = is_sea_state(spec)
    given = {
        "resonant": spec.resonant is not None,
        "harmonics": any(h is not None for h in harmonics.values()),
        "a sea state": spectral,
        "motion_file": spec.motion_file is not None,
    }
    kinds = [name for name, present in given.items() if present]
    if len(kinds) > 1:
        raise ScenarioError(
            f"sea: give one of resonant, harmonics, a sea state (spectrum, "
            f"hs_m, tp_s, ...) or motion_file; got {' and '.join(kinds)}"
        )
    if ship is not None and not spectral:
        raise ScenarioError("ship: only used with a sea state (sea: {hs_m, tp_s, ...})")
    if spectral:
        return _sea_state(spec, ship, crane, preset, folder, slew_deg)
    if spec.motion_file is not None:
        try:
            return seas.measured.load_motion_csv(folder / spec.motion_file), None
        except ValueError as exc:
            raise ScenarioError(f"sea.motion_file: {exc}") from None
    if spec.resonant is not None:
        with _section("sea.resonant", spec.resonant, {"detuning": "detuning"}):
            if preset == "tacs1":
                return params.tacs1_resonant_motion(crane, spec.resonant.detuning), None
            return params.scale_model_resonant_motion(spec.resonant.detuning), None
    motion = {}
    for name, h in harmonics.items():
        if h is None:
            motion[name] = params.Harmonic()
            continue
        amp_key = "amplitude_deg" if name in ("roll", "pitch") else "amplitude_m"
        amp = getattr(h, amp_key)
        with _section(
            f"sea.{name}",
            h,
            {"amplitude": amp_key, "frequency_hz": "frequency_hz", "phase": "phase_deg"},
        ):
            motion[name] = params.Harmonic(
                deg(amp) if amp_key == "amplitude_deg" else amp, h.frequency_hz, deg(h.phase_deg)
            )
    try:
        return params.ShipMotion(**motion), None
    except params.ParameterError as exc:
        name = exc.field.split(".")[0]
        key = "amplitude_deg" if name in ("roll", "pitch") else "amplitude_m"
        raise ScenarioError(
            f"sea.{name}.{key} = {excerpt(getattr(harmonics[name], key))}: {exc}"
        ) from None
