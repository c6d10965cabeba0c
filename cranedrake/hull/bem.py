"""A hull's RAOs by linear potential flow: Capytaine's boundary-element solver on the hull's
mesh, the mass properties of the hull file, the viscous roll damping the potential flow lacks,
and the equations of motion solved as every cranedrake table is (``seas.rao.Hydrodynamics``).

Capytaine (optional: ``pip install 'cranedrake[hull]'``) works in its own conventions: x
forward, y to port, z up; time dependence e^{-i w t}; a wave direction beta measured from +x
toward +y, the direction the waves travel. cranedrake's tables are in MSS's (``seas.rao``):
y starboard, z down, e^{+i w t}, heading mu with 0 following, 90 deg toward starboard. The
conversion is made once, on the coefficients, in ``to_mss``:

* the axes: T = diag(1, -1, -1, 1, -1, -1) on every degree of freedom (a half turn about x:
  sway, heave, pitch and yaw change sign), A -> T A T, B -> T B T, C -> T C T, F -> T F;
* the time dependence: Re{F e^{-i w t}} = Re{conj(F) e^{+i w t}}, so F -> conj(F) (A, B and C
  are real);
* the heading: waves travelling toward starboard (mu = 90 deg) travel toward -y in
  Capytaine's axes, beta = -mu.

The origin is on the waterline above the centre of gravity, which is above the centre of
buoyancy (the ship floats level), so the RAOs are at the centre of gravity and the wave's
phase is referred to it, as ``seas.rao`` wants. Irregular frequencies are removed with a lid
on the waterplane (Capytaine's ``generate_lid``).
"""

from __future__ import annotations

import time

import numpy as np

from cranedrake._extras import import_extra
from cranedrake.hull import geometry
from cranedrake.hull.spec import Hull, HullFileError
from cranedrake.seas.rao import Hydrodynamics, RaoTable

#: A half turn about x: Capytaine's axes (y port, z up) to MSS's (y starboard, z down).
AXES = np.diag([1.0, -1.0, -1.0, 1.0, -1.0, -1.0])
DOF_NAMES = ("Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw")
#: Seconds per frequency per squared panel count (lid included), the basis of the refusal of
#: meshes that would take hours: the T-ACS hull (1294 panels, 30 frequencies, 24 headings)
#: took 21 s, 4.2e-7 s, on a two-core machine of 2026 (Capytaine 3.0, Delhommeau's Green
#: function). ASSUMPTION: other machines differ by a factor of a few.
SECONDS_PER_PANEL2 = 5e-7


def require_capytaine():
    """Capytaine, or an error that says how to install it (the ``hull`` extra)."""
    return import_extra("capytaine", "computing RAOs")


def mesh_of(hull: Hull):
    """(vertices, faces) of the hull's wetted surface in Capytaine's axes, origin on the
    waterline above the centre of buoyancy; checked watertight below the waterline."""
    h = hull.spec.hull
    if h.type == "box":
        v, f = geometry.box_barge(h.length_m, h.beam_m, h.draft_m, h.panels)
    elif h.type == "ship":
        v, f = geometry.ship_hull(
            h.length_m, h.beam_m, h.draft_m, h.block_coefficient, h.bilge_radius_m, h.panels
        )
    else:
        cpt = require_capytaine()
        try:
            mesh = cpt.load_mesh(str(hull.mesh_path()), file_format=h.mesh_format)
        except Exception as exc:  # Capytaine's readers raise many kinds
            raise HullFileError(
                f"hull.mesh_file: {hull.mesh_path()} could not be read ({exc}); give a "
                "format Capytaine reads (hull.mesh_format)"
            ) from None
        if np.max(mesh.vertices[:, 2]) > 0:
            mesh = mesh.immersed_part()
        v, f = np.asarray(mesh.vertices, float), _quads(mesh.faces)
    try:
        geometry.check_closed(v, f, f"hull ({hull.name})")
    except ValueError as exc:
        raise HullFileError(f"hull.mesh_file: {exc}" if h.type == "mesh" else str(exc)) from None
    centre = geometry.centre_of_buoyancy(v, f)
    if abs(centre[1]) > 1e-3 * np.ptp(v[:, 1]):
        raise HullFileError(
            f"hull.mesh_file: the centre of buoyancy is {centre[1]:.3g} m off the centre "
            "line: the hull would list (give a hull symmetric about y = 0)"
        )
    v = v - np.array([centre[0], centre[1], 0.0])
    return v, f


def _quads(faces):
    out = []
    for q in faces:
        q = [int(i) for i in q]
        out.append(q if len(q) == 4 else q + [q[-1]])
    return np.array(out)


def estimated_seconds(panels: int, frequencies: int) -> float:
    """The solve's estimated wall time (``SECONDS_PER_PANEL2``)."""
    return SECONDS_PER_PANEL2 * panels * panels * frequencies


def body_of(hull: Hull, vertices, faces):
    """Capytaine's floating body with its six rigid-body degrees of freedom about the centre
    of gravity and a lid for the irregular frequencies; its inertia matrix (the mass of the
    displaced water, the hull file's radii of gyration); its restoring matrix
    (``geometry.hydrostatic_stiffness``: computed here from the panels, not by Capytaine,
    whose hydrostatics of a mesh open at the waterplane were found wrong in 3.0.0: a third of
    the box's volume); and its properties (z_G, GM, BM [m] in Capytaine's axes, volume, mass,
    draft)."""
    cpt = require_capytaine()
    s = hull.spec
    mesh = cpt.Mesh(vertices, faces, name=hull.name)
    volume = geometry.enclosed_volume(vertices, faces)
    mass = s.rho_kg_m3 * volume
    z_b = geometry.centre_of_buoyancy(vertices, faces)[2]
    draft = -float(np.min(vertices[:, 2]))
    # The waterplane's second moment about x gives BM = I_wp / V (the lid is the waterplane).
    lid = mesh.generate_lid()  # on the waterplane
    bm = geometry.waterplane_integral(vertices, faces, 1, 1) / volume
    if s.mass.kg_m is not None:
        z_g = s.mass.kg_m - draft
        gm = z_b + bm - z_g
        if not gm > 0:
            raise HullFileError(
                f"mass.kg_m: with KG = {s.mass.kg_m:g} m the metacentric height is "
                f"{gm:.3g} m (KB {z_b + draft:.3g} m + BM {bm:.3g} m - KG): GM must be positive"
            )
    else:
        gm = s.mass.gm_m
        z_g = z_b + bm - gm
    k = (s.mass.roll_gyradius_m, s.mass.pitch_gyradius_m, s.mass.yaw_gyradius_m)
    k = (k[0], k[1], k[1] if k[2] is None else k[2])
    body = cpt.FloatingBody(
        mesh=mesh,
        lid_mesh=lid,
        dofs=cpt.rigid_body_dofs(rotation_center=(0.0, 0.0, z_g)),
        center_of_mass=(0.0, 0.0, z_g),
        mass=mass,
        name=hull.name,
    )
    inertia = np.diag([mass, mass, mass, mass * k[0] ** 2, mass * k[1] ** 2, mass * k[2] ** 2])
    stiffness = geometry.hydrostatic_stiffness(vertices, faces, s.rho_kg_m3, s.g_m_s2, z_g)
    props = {"z_g": z_g, "gm": gm, "volume": volume, "mass": mass, "draft": draft, "bm": bm}
    return body, inertia, stiffness, props


def headings_mss(hull: Hull) -> np.ndarray:
    """The hull file's headings [rad], MSS convention, sorted in [0, 2 pi)."""
    return np.sort(np.mod(np.radians(hull.spec.waves.headings_deg), 2 * np.pi))


def frequencies(hull: Hull) -> np.ndarray:
    f = hull.spec.waves.frequencies_rad_s
    return np.linspace(f.min, f.max, f.count)


def solve_bem(hull: Hull, progress: bool = True):
    """Capytaine's dataset of the hull (added mass, radiation damping, excitation forces,
    hydrostatics) at the file's frequencies and headings, with the body's (z_G, GM, volume,
    mass, draft). Refuses a mesh whose estimated solve exceeds ``limits.max_minutes``."""
    cpt = require_capytaine()
    import xarray as xr

    vertices, faces = mesh_of(hull)
    omega = frequencies(hull)
    # The lid adds about its share of the surface: the waterplane's over the wetted area's.
    wetted = float(np.sum(geometry.panel_areas(vertices, faces)))
    lid_share = geometry.waterplane_integral(vertices, faces) / wetted
    n_total = int(len(faces) * (1.0 + lid_share))
    estimate = estimated_seconds(n_total, omega.size)
    limit = hull.spec.limits.max_minutes * 60.0
    if estimate > limit:
        raise HullFileError(
            f"hull: about {n_total} panels (lid included) at {omega.size} frequencies would take "
            f"about {estimate / 60:.0f} min here, above limits.max_minutes = "
            f"{hull.spec.limits.max_minutes:g}: use fewer panels or frequencies, or raise "
            "limits.max_minutes"
        )
    body, inertia, stiffness, props = body_of(hull, vertices, faces)
    depth = hull.spec.waves.water_depth_m
    test = xr.Dataset(
        coords={
            "omega": omega,
            "wave_direction": np.mod(-headings_mss(hull), 2 * np.pi),
            "radiating_dof": list(body.dofs),
            "water_depth": [np.inf if depth is None else depth],
            "rho": [hull.spec.rho_kg_m3],
            "g": [hull.spec.g_m_s2],
        }
    )
    start = time.perf_counter()
    dataset = cpt.BEMSolver().fill_dataset(test, body, hydrostatics=False, progress_bar=progress)
    dataset["hydrostatic_stiffness"] = (("influenced_dof", "radiating_dof"), stiffness)
    dataset["inertia_matrix"] = (("influenced_dof", "radiating_dof"), inertia)
    props["solve_s"] = time.perf_counter() - start
    props["panels"] = int(body.mesh.nb_faces)
    props["lid_panels"] = int(body.lid_mesh.nb_faces) if body.lid_mesh is not None else 0
    return dataset, props


def to_mss(dataset, hull: Hull) -> Hydrodynamics:
    """The dataset's coefficients in MSS's conventions (module docstring), with the viscous
    roll damping of the hull file added (``Hydrodynamics.with_roll_damping``)."""
    dofs = list(DOF_NAMES)
    ds = dataset.sel(influenced_dof=dofs, radiating_dof=dofs)
    a = ds["added_mass"].transpose("influenced_dof", "radiating_dof", "omega").values
    b = ds["radiation_damping"].transpose("influenced_dof", "radiating_dof", "omega").values
    c = ds["hydrostatic_stiffness"].transpose("influenced_dof", "radiating_dof").values
    m = ds["inertia_matrix"].transpose("influenced_dof", "radiating_dof").values
    f = ds["excitation_force"].transpose("influenced_dof", "omega", "wave_direction").values
    t = AXES
    a = np.einsum("ij,jkw,kl->ilw", t, a, t)
    b = np.einsum("ij,jkw,kl->ilw", t, b, t)
    c, m = t @ c @ t, t @ m @ t
    f = np.einsum("ij,jwh->iwh", t, np.conj(f))
    heading = np.mod(-ds["wave_direction"].values, 2 * np.pi)
    order = np.argsort(heading)
    hydro = Hydrodynamics(
        ds["omega"].values,
        heading[order],
        m,
        a,
        b,
        c,
        f[:, :, order],
        {"m": float(m[0, 0]), "g": hull.spec.g_m_s2},
    )
    return hydro.with_roll_damping(hull.roll_damping_ratio)


#: Frequencies of the RAO table: the BEM's coefficients (smooth in frequency) are
#: interpolated onto this many points before the equations of motion are solved, so that the
#: lightly damped roll resonance is resolved (as ``seas.rao.tacs1_proxy`` does).
TABLE_FREQUENCIES = 240


def solve_rao(dataset, hull: Hull) -> tuple[RaoTable, float]:
    """The hull's ``RaoTable`` (MSS conventions, at the centre of gravity) and its undamped
    roll period [s] with the computed added inertia: the equations of motion
    (``Hydrodynamics.solve``) on ``TABLE_FREQUENCIES`` points between the file's lowest and
    highest frequency, the coefficients interpolated from the BEM's."""
    coarse = to_mss(dataset, hull)
    hydro = coarse.interpolated(np.geomspace(coarse.omega[0], coarse.omega[-1], TABLE_FREQUENCIES))
    period = hydro.roll_period()
    speed = hull.spec.speed_m_s
    assumed = " (ASSUMPTION, defaulted)" if hull.roll_damping_assumed else ""
    table = RaoTable(
        hull.name,
        hydro.omega,
        hydro.heading,
        hydro.solve(),
        source=(
            f"Capytaine BEM of hull file {hull.name!r}; roll damping ratio "
            f"{hull.roll_damping_ratio:g}{assumed}; roll period {period:.3f} s; "
            f"solved at zero speed (speed {speed:g} m/s: encounter frequency only)"
        ),
    )
    return table, period
