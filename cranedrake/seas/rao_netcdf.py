"""RAO tables as NetCDF, through xarray (``pip install 'cranedrake[hull]'``): ``to_netcdf``
writes an ``RaoTable`` and, when it came from the boundary-element solver, Capytaine's own
dataset beside it (added mass, radiation damping, excitation forces, in Capytaine's
conventions, its complex values split along a dimension ``complex`` = (re, im) by Capytaine's
``separate_complex_values``); ``from_netcdf`` reads the table back.

The table's variables carry cranedrake's conventions (``seas.rao``), stated in the file's
attributes: ``rao_real`` and ``rao_imag`` (dof, omega, heading), headings in rad (MSS: 0
following, pi/2 toward starboard, pi head), x forward, y starboard, z down, motions at the
centre of gravity per metre of wave amplitude, time dependence e^{+i w t}. Capytaine's
variables keep its own names and coordinates (``wave_direction``, the direction the waves
travel from +x toward +y to port; e^{-i w t}); the file says so. Written in NetCDF 3 (scipy's
writer: no HDF5 library needed), atomically.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from cranedrake._extras import import_extra
from cranedrake.seas.rao import DOFS, RaoTable

CONVENTIONS = (
    "cranedrake RAO table (variables rao_real, rao_imag; dims dof, omega, heading): MSS axes "
    "(x forward, y starboard, z down), motions at the centre of gravity per metre of wave "
    "amplitude (surge, sway, heave m/m; roll, pitch, yaw rad/m), response Re{RAO a e^{+iwt}}, "
    "omega in rad/s, heading in rad with 0 following, pi/2 waves travelling toward starboard, "
    "pi head seas. Capytaine's variables (added_mass, radiation_damping, excitation_force "
    "and its parts with a dim complex = (re, im); dims omega_bem, influenced_dof, "
    "radiating_dof, wave_direction) are in Capytaine's conventions: x "
    "forward, y port, z up, e^{-iwt}, wave_direction the direction the waves travel, from +x "
    "toward +y; they are about the rotation_center."
)


def _xarray():
    return import_extra("xarray", "NetCDF RAO tables")


def table_dataset(table: RaoTable, capytaine_dataset=None):
    """The xarray dataset of ``table`` (and of Capytaine's dataset, when given)."""
    xr = _xarray()
    ds = xr.Dataset(
        {
            "rao_real": (("dof", "omega", "heading"), table.rao.real),
            "rao_imag": (("dof", "omega", "heading"), table.rao.imag),
        },
        coords={"dof": list(DOFS), "omega": table.omega, "heading": table.heading},
        attrs={"conventions": CONVENTIONS, "name": table.name, "source": table.source},
    )
    ds["omega"].attrs["units"] = "rad/s"
    ds["heading"].attrs["units"] = "rad (MSS: 0 following, pi/2 toward starboard, pi head)"
    if capytaine_dataset is not None:
        from capytaine.io.xarray import separate_complex_values

        cpt = separate_complex_values(capytaine_dataset)
        keep = [
            v
            for v in cpt.data_vars
            if v
            in (
                "added_mass",
                "radiation_damping",
                "excitation_force",
                "diffraction_force",
                "Froude_Krylov_force",
                "hydrostatic_stiffness",
                "inertia_matrix",
            )
        ]
        cpt = cpt[keep].rename({"omega": "omega_bem"})
        cpt = cpt.assign_coords(  # Capytaine's dof names are pandas categories
            {
                c: [str(v) for v in cpt[c].values]
                for c in ("influenced_dof", "radiating_dof")
                if c in cpt.coords
            }
        )
        cpt = cpt.drop_vars([c for c in cpt.coords if c not in cpt.dims and c != "omega_bem"])
        for name in cpt.data_vars:
            cpt[name].attrs = {}
        ds = ds.merge(cpt)
        ds.attrs["capytaine"] = "variables in Capytaine's conventions (see conventions)"
    return ds


def to_netcdf(table: RaoTable, path, capytaine_dataset=None, attrs=None) -> Path:
    """Write ``table`` (and Capytaine's dataset, and any further global ``attrs``) as NetCDF,
    atomically."""
    from cranedrake.files.outputs import atomic_write

    ds = table_dataset(table, capytaine_dataset)
    ds.attrs.update(attrs or {})
    data = ds.to_netcdf(None, engine="scipy")  # bytes of a NetCDF 3 file
    return atomic_write(path, lambda f: f.write(bytes(data)), "wb")


def from_netcdf(path, name: str | None = None) -> RaoTable:
    """An ``RaoTable`` from a NetCDF file written by ``to_netcdf`` (or any file with
    ``rao_real``, ``rao_imag`` over (dof, omega, heading) in cranedrake's conventions)."""
    xr = _xarray()
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"{path}: not a regular file")
    try:
        with xr.open_dataset(path, engine="scipy") as ds:
            for key in ("rao_real", "rao_imag"):
                if key not in ds or ds[key].dims != ("dof", "omega", "heading"):
                    raise ValueError(f"{path}: no variable {key} over (dof, omega, heading)")
            dofs = [str(d) for d in ds["dof"].values]
            if dofs != list(DOFS):
                raise ValueError(f"{path}: dof must be {', '.join(DOFS)} in order; got {dofs}")
            rao = ds["rao_real"].values + 1j * ds["rao_imag"].values
            return RaoTable(
                name or str(ds.attrs.get("name", path.stem)),
                np.asarray(ds["omega"].values, float),
                np.asarray(ds["heading"].values, float),
                rao,
                source=str(ds.attrs.get("source", path)),
            )
    except (OSError, TypeError, KeyError) as exc:
        raise ValueError(f"{path}: not a NetCDF RAO table ({exc})") from None
