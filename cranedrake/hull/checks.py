"""Checks of the hull's potential-flow RAOs against independent results (the tests and
``reproduce``'s ``hull.*`` keys call them):

* ``box_long_waves``: a box barge in long beam waves follows the water: heave and sway RAOs
  -> 1 m/m (the surface particles' vertical and horizontal excursions in deep water), roll ->
  the wave slope k = w^2 / g per metre.
* ``box_roll_period``: the roll RAO's peak period against the closed form
  T = 2 pi sqrt((m k_xx^2 + A44) / (rho g V GM)), with the box's GM = T/2 + B^2 / (12 T) - KG
  in closed form and A44 the computed added inertia at the roll frequency.
* ``haskind``: the excitation force from the radiation potentials and the incident wave alone
  (Haskind's relation, Newman 1977 sec 6.18),
  X_j = -i w rho int_S (phi_0 n_j - phi_j^v dphi_0/dn) dS, phi_j^v the radiation potential of
  unit velocity (Capytaine's radiation problems are of unit amplitude: phi_j = -i w phi_j^v),
  against the diffraction solution's Froude-Krylov plus diffraction force.
* ``s175_like``: a ship-shaped hull with the S175's main particulars against the S175's
  ShipX RAOs (``seas.rao.s175``): the median difference of the amplitudes, a figure to
  report (the hull shapes differ), not a bound.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import yaml

from cranedrake.hull import bem
from cranedrake.hull.spec import parse_hull

BOX = {
    "name": "box_check",
    "hull": {"type": "box", "length_m": 40.0, "beam_m": 10.0, "draft_m": 2.5, "panels": 300},
    "mass": {"kg_m": 2.5, "roll_gyradius_m": 3.5, "pitch_gyradius_m": 11.0},
    "waves": {"frequencies_rad_s": {"min": 0.1, "max": 1.6, "count": 16}, "headings_deg": [90]},
    "roll_damping_ratio": 0.02,
}
S175_LIKE = {
    "name": "s175_like",
    "hull": {
        "type": "ship",
        "length_m": 175.0,
        "beam_m": 25.4,
        "draft_m": 9.5,
        "block_coefficient": 0.57,
        "bilge_radius_m": 2.0,  # ASSUMPTION: not among the S175's published particulars
        "panels": 700,
    },
    # The S175 file's GM_T 0.996 m and k44 8.33 m; k55 0.25 L (ASSUMPTION).
    "mass": {"gm_m": 0.996, "roll_gyradius_m": 8.33, "pitch_gyradius_m": 43.75},
    "waves": {
        "frequencies_rad_s": {"min": 0.2, "max": 1.4, "count": 13},
        "headings_deg": [90, 180],
    },
}


def hull_from(data: dict):
    """A ``Hull`` from a dict of hull-file keys (its cache key: the dict as YAML)."""
    return parse_hull(data, name=data["name"], content=yaml.safe_dump(data).encode())


def box_long_waves(data: dict = BOX) -> dict:
    """Heave, sway and roll of the box at the lowest frequency in beam seas, and roll over
    the wave slope there."""
    from cranedrake.hull import compute

    hull = hull_from(data)
    table, _, _ = compute(hull, progress=False)
    j = int(np.argmin(np.abs(table.heading - math.pi / 2)))
    w = table.omega[0]
    k = w * w / hull.spec.g_m_s2
    return {
        "omega": float(w),
        "heave": float(abs(table.rao[2, 0, j])),
        "sway": float(abs(table.rao[1, 0, j])),
        "roll_over_slope": float(abs(table.rao[3, 0, j]) / k),
    }


def box_roll_period(data: dict = BOX) -> dict:
    """The roll RAO's peak period in beam seas (parabola through the three points around the
    table's largest) and the closed form's (module docstring)."""
    from cranedrake.hull import compute

    hull = hull_from(data)
    table, dataset, _ = compute(hull, progress=False)
    s, h = hull.spec, hull.spec.hull
    j = int(np.argmin(np.abs(table.heading - math.pi / 2)))
    amp = np.abs(table.rao[3, :, j])
    i = int(np.clip(np.argmax(amp), 1, amp.size - 2))
    x = np.log(table.omega[i - 1 : i + 2])
    c = np.polyfit(x, amp[i - 1 : i + 2], 2)
    w_peak = math.exp(-c[1] / (2 * c[0]))
    # The closed form's restoring and inertia in place of the panels' and the file's; the
    # BEM's added inertia, at the roll frequency (``Hydrodynamics.roll_period``'s fixed point).
    volume = h.length_m * h.beam_m * h.draft_m
    mass = s.rho_kg_m3 * volume
    gm = h.draft_m / 2 + h.beam_m**2 / (12 * h.draft_m) - s.mass.kg_m
    hydro = bem.to_mss(dataset, hull)
    restoring, inertia = hydro.restoring.copy(), hydro.mass_matrix.copy()
    restoring[3, 3] = s.rho_kg_m3 * s.g_m_s2 * volume * gm
    inertia[3, 3] = mass * s.mass.roll_gyradius_m**2
    period = dataclasses.replace(hydro, restoring=restoring, mass_matrix=inertia).roll_period()
    return {
        "peak_period_s": 2 * math.pi / w_peak,
        "closed_form_period_s": period,
        "rel_err": abs(period * w_peak / (2 * math.pi) - 1.0),
        "gm_closed_form_m": gm,
    }


#: The box of the Haskind check, on a finer mesh: the relation holds to the discretisation's
#: error (1.7 % on roll at 300 panels, 0.35 % at 1200).
BOX_FINE = {**BOX, "hull": {**BOX["hull"], "panels": 600}}


def haskind(data: dict = BOX_FINE, omega: float = 0.8, heading_deg: float = 60.0) -> dict:
    """Haskind's excitation force against the diffraction solution's, per degree of freedom,
    at one frequency and an oblique heading (MSS degrees), in Capytaine's axes: the relative
    errors |X_H - X_D| / |X_D| and the largest over the degrees of freedom whose force is at
    least 1 % of the largest force (or moment)."""
    cpt = bem.require_capytaine()
    from capytaine.bem.airy_waves import (
        airy_waves_potential,
        airy_waves_velocity,
        froude_krylov_force,
    )

    hull = hull_from(data)
    vertices, faces = bem.mesh_of(hull)
    body, _, _, _ = bem.body_of(hull, vertices, faces)
    rho = hull.spec.rho_kg_m3
    solver = cpt.BEMSolver()
    problem = cpt.DiffractionProblem(
        body=body, wave_direction=-math.radians(heading_deg), omega=omega, rho=rho
    )
    diffraction = solver.solve(problem)
    fk = froude_krylov_force(problem)
    mesh = body.mesh
    centres, normals, areas = mesh.faces_centers, mesh.faces_normals, mesh.faces_areas
    phi0 = airy_waves_potential(centres, problem)
    dphi0 = np.sum(airy_waves_velocity(centres, problem) * normals, axis=1)
    errors, forces = {}, {}
    for name, dof in body.dofs.items():
        n_j = np.sum(dof.evaluate_motion_at_points(centres) * normals, axis=1)
        radiation = solver.solve(
            cpt.RadiationProblem(body=body, radiating_dof=name, omega=omega, rho=rho),
            keep_details=True,
        )
        phi_v = radiation.potential[: mesh.nb_faces] / (-1j * omega)  # of unit velocity
        x_h = -1j * omega * rho * np.sum((phi0 * n_j - phi_v * dphi0) * areas)
        x_d = fk[name] + diffraction.forces[name]
        forces[name] = abs(x_d)
        errors[name] = float(abs(x_h - x_d) / abs(x_d))
    # Forces and moments apart: a component below 1 % of its kind's largest is no test.
    kept = [
        name
        for group in (bem.DOF_NAMES[:3], bem.DOF_NAMES[3:])
        for name in group
        if forces[name] >= 0.01 * max(forces[n] for n in group)
    ]
    return {"errors": errors, "max_rel_err": max(errors[name] for name in kept)}


def s175_like(data: dict = S175_LIKE) -> dict:
    """Median differences of the RAO amplitudes, relative to the S175's largest in each
    comparison, over the frequencies both tables have: heave and roll in beam seas, heave and
    pitch in head seas."""
    from cranedrake.hull import compute
    from cranedrake.seas import rao

    table, _, props = compute(hull_from(data), progress=False)
    ref = rao.s175(0.0)
    w = ref.omega[(ref.omega >= table.omega[0]) & (ref.omega <= table.omega[-1])]
    out = {"roll_period_s": props["roll_period_s"]}
    for key, dof, heading in (
        ("heave_beam", 2, 90.0),
        ("roll_beam", 3, 90.0),
        ("heave_head", 2, 180.0),
        ("pitch_head", 4, 180.0),
    ):
        h = np.full(w.shape, math.radians(heading))
        a, b = np.abs(table.at(w, h)[dof]), np.abs(ref.at(w, h)[dof])
        out[key] = float(np.median(np.abs(a - b)) / np.max(b))
    out["heave_median_rel_diff"] = float(np.median([out["heave_beam"], out["heave_head"]]))
    return out
