"""The user's own hull: its RAOs by linear potential flow (Capytaine), cached by the hull
file's content, written as CSV and NetCDF, and plotted.

* ``spec``: the hull file (``load_hull``; its keys in the module docstring).
* ``geometry``: the built-in parametric hulls (a box barge, a ship-shaped hull), the checks
  of a mesh, and the hydrostatics from the panels.
* ``bem``: the boundary-element solve and the conventions' conversion to cranedrake's
  (``seas.rao``).
* ``plots``: amplitude and phase per degree of freedom against period, per heading.

``rao_table_of(path)`` is what a ship key (``ship: {rao: HULL.yaml}``) calls: the table from
the cache when the hull file (and its mesh file) and the code that computes it are unchanged,
else computed and cached. ``run(path, out)`` is ``cranedrake rao``.
"""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path

from cranedrake.hull.spec import Hull, HullFileError, load_hull

__all__ = ["Hull", "HullFileError", "load_hull", "rao_table_of", "cache_dir", "run"]


def cache_dir() -> Path:
    """Where computed tables are kept: ``$CRANEDRAKE_CACHE_DIR/rao`` or
    ``~/.cache/cranedrake/rao``."""
    root = os.environ.get("CRANEDRAKE_CACHE_DIR")
    base = Path(root) if root else Path.home() / ".cache" / "cranedrake"
    return base / "rao"


def cache_key(hull: Hull) -> str:
    """The hull file's (and mesh file's) bytes, the sources that turn them into a table and
    store it, and Capytaine's version: any change to one recomputes."""
    from cranedrake.hull import bem

    digest = hashlib.sha256(hull.content)
    here = Path(__file__).resolve().parent
    seas = here.parent / "seas"
    for path in sorted(here.glob("*.py")) + [seas / "rao.py", seas / "rao_netcdf.py"]:
        digest.update(path.read_bytes())
    digest.update(bem.require_capytaine().__version__.encode())
    return digest.hexdigest()[:32]


def compute(hull: Hull, progress: bool = True, use_cache: bool = True):
    """(table, Capytaine's dataset, the body's properties) of ``hull``: from the cache when
    there, else solved and cached (the NetCDF file, written atomically)."""
    import xarray as xr

    from cranedrake.hull import bem
    from cranedrake.seas import rao_netcdf

    path = cache_dir() / f"{hull.name}-{cache_key(hull)}.nc"
    if use_cache and path.is_file():
        table = rao_netcdf.from_netcdf(path)
        with xr.open_dataset(path, engine="scipy") as ds:
            props = json.loads(ds.attrs.get("hull_properties", "{}"))
            dataset = _capytaine_part(ds.load())
        return table, dataset, props
    dataset, props = bem.solve_bem(hull, progress=progress)
    table, period = bem.solve_rao(dataset, hull)
    props = {k: float(v) for k, v in props.items()}
    props["roll_period_s"] = period
    path.parent.mkdir(parents=True, exist_ok=True)
    rao_netcdf.to_netcdf(table, path, dataset, {"hull_properties": json.dumps(props)})
    return table, dataset, props


def _capytaine_part(ds):
    """Capytaine's variables of a cached file, complex values merged, omega named back."""
    from capytaine.io.xarray import merge_complex_values

    names = [v for v in ds.data_vars if not v.startswith("rao_")]
    part = ds[names].rename({"omega_bem": "omega"})
    return merge_complex_values(part)


def rao_table_of(path, progress: bool = False):
    """The ``RaoTable`` of a hull file (cached; ``compute``)."""
    return compute(load_hull(path), progress=progress)[0]


def run(path, out, progress: bool = True) -> dict:
    """``cranedrake rao HULL.yaml --out DIR``: the table as CSV and NetCDF, the RAO plots and
    a summary (JSON) in ``out``; returns the summary."""
    from cranedrake.files.outputs import output_folder, save_png, write_text
    from cranedrake.hull import plots
    from cranedrake.seas import rao_csv, rao_netcdf

    hull = load_hull(path)
    table, dataset, props = compute(hull, progress=progress)
    out = output_folder(out)
    stem = f"{hull.name}_rao"
    rao_csv.to_csv(table, out / f"{stem}.csv")
    rao_netcdf.to_netcdf(table, out / f"{stem}.nc", dataset)
    save_png(out / f"{stem}.png", plots.rao_figure(table))
    summary = {
        "name": hull.name,
        "source": table.source,
        "roll_damping_ratio": hull.roll_damping_ratio,
        "roll_damping_assumed": hull.roll_damping_assumed,
        **props,
        "files": [f"{stem}.csv", f"{stem}.nc", f"{stem}.png"],
    }
    write_text(out / f"{stem}.json", json.dumps(summary, indent=2))
    return summary
