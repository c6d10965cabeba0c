"""The hull file: a YAML description of a ship's hull, its mass properties and the waves to
compute its RAOs in (``cranedrake rao HULL.yaml``; ``hull.rao_table``). Loaded as scenario
files are: a strict YAML parse, a check of every key's name and kind that names the field
(``files.scenario_schema.check_schema``), then Drake's ``yaml_load_typed`` onto ``HullFile``,
then the ranges.

    name: tacs1_bem                  # the table's name (default: the file's stem)
    hull:
      type: ship                     # box | ship | mesh
      length_m: 192.9                # box, ship: length between perpendiculars
      beam_m: 23.16
      draft_m: 9.0
      depth_m: 15.0                  # keel to deck: the draft must be below it
      block_coefficient: 0.60        # ship only
      bilge_radius_m: 2.0            # ship only (0: square bilges)
      mesh_file: null                # mesh: a file Capytaine reads (relative to this file),
                                     #   x forward, y to port, z up, the waterline at z = 0
                                     #   (clipped there); the hull symmetric about y = 0
      mesh_format: null              #   its format when the suffix does not say (e.g. gdf)
      panels: 800                    # box, ship: about this many panels on the wetted surface
    mass:
      kg_m: 6.65                     # the centre of gravity above the keel, or
      gm_m: null                     #   the transverse metacentric height (exactly one)
      roll_gyradius_m: 8.8           # radii of gyration about the centre of gravity
      pitch_gyradius_m: 48.2
      yaw_gyradius_m: null           # default: the pitch radius
    waves:
      frequencies_rad_s: {min: 0.2, max: 1.6, count: 36}
      headings_deg: [0, 30, 60, 90, 120, 150, 180]   # MSS: 0 following, 90 toward starboard
      water_depth_m: null            # null: deep water
    speed_m_s: 0.0                   # forward speed: the encounter frequency only (below)
    roll_damping_ratio: null         # viscous roll damping, a fraction of critical; null:
                                     #   0.05 (ASSUMPTION, as tacs1_proxy)
    limits:
      max_minutes: 30                # refuse a mesh whose estimated solve takes longer
    rho_kg_m3: 1025.0
    g_m_s2: 9.81

The hull's displacement is the mesh's (rho times the volume below the waterline). The
centre of gravity is placed above the centre of buoyancy, so that the ship floats level.
Forward speed: the potential flow is solved at zero speed, and a ship at speed meets the
waves at the encounter frequency (``seas.waves``), as every table in cranedrake does; speed
is recorded in the table's source, not used in the solve.
"""

from dataclasses import dataclass, field
from pathlib import Path

import yaml
from pydrake.common.yaml import yaml_load_typed

from cranedrake.files.scenario_schema import ScenarioError, _required, check_schema
from cranedrake.files.yaml_strict import StrictYamlError, load_yaml_file
from cranedrake.params import excerpt

#: ASSUMPTION: the viscous roll damping the potential flow lacks, a fraction of critical
#: (bilge keels; ships lie between about 0.03 and 0.1), as ``seas.rao.ROLL_DAMPING_RATIO``.
DEFAULT_ROLL_DAMPING_RATIO = 0.05
HULL_TYPES = ("box", "ship", "mesh")


class HullFileError(ValueError):
    """A malformed hull file; the message names the field and what is allowed."""


@dataclass
class FrequencySpec:
    min: float | None = _required("the lowest wave frequency [rad/s]")
    max: float | None = _required("the highest wave frequency [rad/s]")
    count: int | None = _required("the number of frequencies, at least 2")


@dataclass
class HullShapeSpec:
    type: str | None = _required("one of box | ship | mesh", HULL_TYPES)
    length_m: float | None = None
    beam_m: float | None = None
    draft_m: float | None = None
    depth_m: float | None = None
    block_coefficient: float | None = None
    bilge_radius_m: float = 0.0
    mesh_file: str | None = None
    mesh_format: str | None = None
    panels: int = 800


@dataclass
class MassSpec:
    kg_m: float | None = None
    gm_m: float | None = None
    roll_gyradius_m: float | None = _required("the roll radius of gyration [m]")
    pitch_gyradius_m: float | None = _required("the pitch radius of gyration [m]")
    yaw_gyradius_m: float | None = None


@dataclass
class WavesSpec:
    frequencies_rad_s: FrequencySpec | None = _required("{min, max, count} [rad/s]")
    headings_deg: list[float] = field(default_factory=lambda: [0.0, 45.0, 90.0, 135.0, 180.0])
    water_depth_m: float | None = None


@dataclass
class LimitsSpec:
    max_minutes: float = 30.0


@dataclass
class HullFile:
    name: str | None = None
    hull: HullShapeSpec | None = _required("a section: type and dimensions, or a mesh file")
    mass: MassSpec | None = _required("a section: kg_m or gm_m, and the radii of gyration")
    waves: WavesSpec | None = _required("a section: frequencies_rad_s and headings_deg")
    speed_m_s: float = 0.0
    roll_damping_ratio: float | None = None
    limits: LimitsSpec = field(default_factory=LimitsSpec)
    rho_kg_m3: float = 1025.0
    g_m_s2: float = 9.81


@dataclass(frozen=True)
class Hull:
    """A checked hull file: the spec, its name, its folder (for the mesh file) and the bytes
    that identify it (the hull file's and the mesh file's: the cache key)."""

    spec: HullFile
    name: str
    folder: Path
    content: bytes
    roll_damping_assumed: bool

    @property
    def roll_damping_ratio(self) -> float:
        r = self.spec.roll_damping_ratio
        return DEFAULT_ROLL_DAMPING_RATIO if r is None else r

    def mesh_path(self) -> Path:
        return self.folder / self.spec.hull.mesh_file


def _positive(value, where: str, what: str = "a positive number") -> None:
    if value is None or not (value > 0 and value < float("inf")):
        raise HullFileError(f"{where}: expected {what}; got {excerpt(value)}")


def check_hull(spec: HullFile) -> None:
    """The ranges and combinations of a hull file (each message names the field)."""
    h, m, w = spec.hull, spec.mass, spec.waves
    if h.type in ("box", "ship"):
        for key in ("length_m", "beam_m", "draft_m"):
            _positive(getattr(h, key), f"hull.{key}", f"a positive length [m] for a {h.type} hull")
        if h.depth_m is not None:
            _positive(h.depth_m, "hull.depth_m")
            if not h.draft_m < h.depth_m:
                raise HullFileError(
                    f"hull.draft_m: {h.draft_m:g} m is not below the depth "
                    f"hull.depth_m = {h.depth_m:g} m: the deck would be under water"
                )
        if h.mesh_file is not None:
            raise HullFileError(f"hull.mesh_file: only with type: mesh (this hull is a {h.type})")
        if not 40 <= h.panels <= 20_000:
            raise HullFileError(f"hull.panels: expected 40 to 20000; got {excerpt(h.panels)}")
    if h.type == "ship":
        cb = h.block_coefficient
        if cb is None or not 0.35 <= cb <= 0.95:
            raise HullFileError(
                f"hull.block_coefficient: expected 0.35 to 0.95 for a ship hull; got {excerpt(cb)}"
            )
        if not 0 <= h.bilge_radius_m <= min(h.beam_m / 2, h.draft_m):
            raise HullFileError(
                f"hull.bilge_radius_m: expected 0 to min(beam / 2, draft) = "
                f"{min(h.beam_m / 2, h.draft_m):g} m; got {excerpt(h.bilge_radius_m)}"
            )
    if h.type == "mesh" and not h.mesh_file:
        raise HullFileError("hull.mesh_file: required with type: mesh (a file Capytaine reads)")
    if (m.kg_m is None) == (m.gm_m is None):
        raise HullFileError(
            "mass: give exactly one of kg_m (centre of gravity above the keel) and gm_m "
            f"(metacentric height); got kg_m = {excerpt(m.kg_m)}, gm_m = {excerpt(m.gm_m)}"
        )
    if m.gm_m is not None and not m.gm_m > 0:
        raise HullFileError(
            f"mass.gm_m: expected a positive metacentric height (GM <= 0 capsizes); "
            f"got {excerpt(m.gm_m)}"
        )
    if m.kg_m is not None:
        _positive(m.kg_m, "mass.kg_m")
    for key in ("roll_gyradius_m", "pitch_gyradius_m"):
        _positive(getattr(m, key), f"mass.{key}")
    if m.yaw_gyradius_m is not None:
        _positive(m.yaw_gyradius_m, "mass.yaw_gyradius_m")
    f = w.frequencies_rad_s
    _positive(f.min, "waves.frequencies_rad_s.min", "a positive frequency [rad/s]")
    _positive(f.max, "waves.frequencies_rad_s.max", "a positive frequency [rad/s]")
    if not f.max > f.min:
        raise HullFileError(
            f"waves.frequencies_rad_s: max ({f.max:g}) must be above min ({f.min:g})"
        )
    if f.count is None or not 2 <= f.count <= 400:
        raise HullFileError(
            f"waves.frequencies_rad_s.count: expected 2 to 400 frequencies; got {excerpt(f.count)}"
        )
    if not w.headings_deg:
        raise HullFileError("waves.headings_deg: expected at least one heading [deg]")
    headings = sorted(x % 360.0 for x in w.headings_deg)
    if any(b - a < 1e-9 for a, b in zip(headings, headings[1:])):
        raise HullFileError(
            f"waves.headings_deg: each direction once (0 and 360 are the same); got "
            f"{excerpt(w.headings_deg)}"
        )
    if w.water_depth_m is not None:
        _positive(w.water_depth_m, "waves.water_depth_m", "a positive depth [m], or null (deep)")
        draft = h.draft_m if h.type != "mesh" else None
        if draft is not None and not w.water_depth_m > draft:
            raise HullFileError(
                f"waves.water_depth_m: {w.water_depth_m:g} m is not below the keel "
                f"(draft {draft:g} m)"
            )
    if not (0.0 <= spec.speed_m_s < 20.0):
        raise HullFileError(f"speed_m_s: expected 0 to 20 m/s; got {excerpt(spec.speed_m_s)}")
    r = spec.roll_damping_ratio
    if r is not None and not 0.0 <= r < 1.0:
        raise HullFileError(f"roll_damping_ratio: expected 0 to 1 (of critical); got {excerpt(r)}")
    _positive(spec.limits.max_minutes, "limits.max_minutes", "a positive time [min]")
    _positive(spec.rho_kg_m3, "rho_kg_m3", "a positive density [kg/m^3]")
    _positive(spec.g_m_s2, "g_m_s2", "a positive gravity [m/s^2]")


def parse_hull(data, folder: Path = Path("."), name: str = "hull", content: bytes = b"") -> Hull:
    """A ``Hull`` from parsed YAML; raises ``HullFileError``."""
    try:
        check_schema(data, HullFile)
        spec = yaml_load_typed(schema=HullFile, data=yaml.safe_dump(data))
    except ScenarioError as exc:
        raise HullFileError(str(exc).replace("scenario:", "hull file:")) from None
    except (RuntimeError, TypeError) as exc:
        raise HullFileError(f"hull file: {exc}") from None
    check_hull(spec)
    if spec.hull.type == "mesh":
        path = folder / spec.hull.mesh_file
        if not path.is_file():
            raise HullFileError(f"hull.mesh_file: {path} is not a file")
        content += path.read_bytes()
    return Hull(
        spec,
        spec.name or name,
        folder,
        content,
        roll_damping_assumed=spec.roll_damping_ratio is None,
    )


def load_hull(path) -> Hull:
    """Read and check a hull file; raises ``HullFileError`` starting with the file's path."""
    path = Path(path)
    try:
        data = load_yaml_file(path)
        return parse_hull(data, path.parent, path.stem, path.read_bytes())
    except (HullFileError, StrictYamlError) as exc:
        raise HullFileError(f"{path}: {exc}") from None
