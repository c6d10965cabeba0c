"""The hull's wetted surface as panels: the built-in parametric hulls and the checks of any mesh.

Axes are the boundary-element solver's (Capytaine's): x forward, y to port, z up, the calm
waterline at z = 0, the origin on the waterline above the centre of gravity (so that the wave's
phase is referred to the centre of gravity, as ``seas.rao`` wants it). Only the part below the
waterline is meshed; the waterplane is left open, as a surface-piercing body's mesh is.

* ``box_barge``: a rectangular barge, L x B x T, flat sides, square bilges.
* ``ship_hull``: a ship-shaped hull of length L, beam B, draft T, block coefficient Cb and bilge
  radius R. Its sections are a rectangle with rounded bilges, of midship coefficient
  Cm = 1 - (4 - pi) R^2 / (2 B T). They are scaled in breadth by f(x) = 1 - |2 x / L|^n
  and their bilge radius by sqrt(f), so that each section's area is f Cm B T. With
  n = Cp / (1 - Cp), from the prismatic coefficient Cp = Cb / Cm, the displaced volume is
  Cb L B T: the integral of f over the length is L n / (n + 1) = L Cp. The radius is clamped
  to the half breadth near the stems, and the panels facet the bilge, so the mesh's own
  volume (the one used) is a little less. The hull is
  symmetric fore and aft, so its centre of buoyancy, and the centre of gravity of a ship in
  equilibrium, is at midships. It is a parametric form, not a lines plan: a ship's own mesh is
  better when there is one.

``check_closed`` refuses a mesh that is not watertight below the waterline (every edge below
z = 0 shared by exactly two panels, the waterline's edges by one) or whose normals are not
consistent (each shared edge run one way in one panel and the other way in the other), or
point into the hull.
"""

from __future__ import annotations

import math

import numpy as np

from cranedrake.params import require


def midship_coefficient(beam: float, draft: float, bilge_radius: float) -> float:
    """Cm of a rectangular section B x T with two bilge radii R: 1 - (4 - pi) R^2 / (2 B T)."""
    return 1.0 - (4.0 - math.pi) * bilge_radius**2 / (2.0 * beam * draft)


def fullness_exponent(block_coefficient: float, midship: float) -> float:
    """n of the breadth scaling 1 - |2 x / L|^n that gives the prismatic coefficient
    Cp = Cb / Cm: n = Cp / (1 - Cp)."""
    cp = block_coefficient / midship
    require(
        0.5 <= cp < 1.0,
        "block_coefficient",
        f"with the bilge radius, a prismatic coefficient Cb / Cm in [0.5, 1) (Cm = {midship:.3f})",
        block_coefficient,
    )
    return cp / (1.0 - cp)


def _section(
    half_beam: float, draft: float, radius: float, n_bottom: int, n_bilge: int, n_side: int
):
    """Points (y, z) of a starboard-half section from the keel (y = 0, z = -T) to the
    waterline (y = B/2, z = 0): the flat bottom, the bilge's quarter circle, the flat side."""
    r = min(radius, half_beam, draft)
    pts = [(y, -draft) for y in np.linspace(0.0, half_beam - r, n_bottom + 1)]
    for a in np.linspace(-math.pi / 2, 0.0, n_bilge + 1)[1:]:
        pts.append((half_beam - r + r * math.cos(a), -draft + r + r * math.sin(a)))
    for z in np.linspace(-draft + r, 0.0, n_side + 1)[1:]:
        pts.append((half_beam, z))
    return np.array(pts)


def ship_hull(
    length: float,
    beam: float,
    draft: float,
    block_coefficient: float,
    bilge_radius: float,
    panels: int = 800,
):
    """(vertices, faces) of the ship-shaped hull (module docstring), about ``panels`` quads on
    the wetted surface (both sides). Stations are spaced by a cosine law, closer at the ends."""
    cm = midship_coefficient(beam, draft, bilge_radius)
    n = fullness_exponent(block_coefficient, cm)
    girth = beam / 2 + draft
    per_side = max(panels // 2, 40)
    n_x = max(int(round(math.sqrt(per_side * length / girth))), 8)
    n_g = max(per_side // n_x, 4)
    n_bilge = max(n_g // 3, 2) if bilge_radius > 0 else 0
    n_bottom = max((n_g - n_bilge) * beam // (beam + 2 * draft), 1)
    n_side = max(n_g - n_bilge - int(n_bottom), 1)
    x = -0.5 * length * np.cos(np.linspace(0.0, math.pi, n_x + 1))
    rows = []
    for xi in x:
        f = max(1.0 - abs(2.0 * xi / length) ** n, 0.0)
        sec = _section(
            0.5 * beam * f, draft, bilge_radius * math.sqrt(f), int(n_bottom), n_bilge, n_side
        )
        rows.append(np.column_stack([np.full(len(sec), xi), sec]))
    return _outward(*_sides(np.array(rows)))


def box_barge(length: float, beam: float, draft: float, panels: int = 600):
    """(vertices, faces) of the box barge's wetted surface, about ``panels`` quads."""
    area = length * beam + 2 * draft * (length + beam)
    h = math.sqrt(area / panels)
    n_x = max(int(math.ceil(length / h)), 2)
    n_y = max(int(math.ceil(beam / 2 / h)), 1)
    n_z = max(int(math.ceil(draft / h)), 1)
    x = np.linspace(-length / 2, length / 2, n_x + 1)
    sec = [(y, -draft) for y in np.linspace(0.0, beam / 2, n_y + 1)]
    sec += [(beam / 2, z) for z in np.linspace(-draft, 0.0, n_z + 1)[1:]]
    sec = np.array(sec)
    rows = np.array([np.column_stack([np.full(len(sec), xi), sec]) for xi in x])
    vertices, faces = _outward(*_sides(rows))
    # The flat ends (transoms): a grid on x = +-L/2 below the waterline, both halves.
    ys = np.linspace(-beam / 2, beam / 2, 2 * n_y + 1)
    zs = np.linspace(-draft, 0.0, n_z + 1)
    verts, quads = [vertices], [faces]
    offset = len(vertices)
    for xe, sign in ((length / 2, 1.0), (-length / 2, -1.0)):
        grid = np.array([[(xe, y, z) for z in zs] for y in ys])
        idx = offset + np.arange(grid.shape[0] * grid.shape[1]).reshape(grid.shape[:2])
        verts.append(grid.reshape(-1, 3))
        offset += grid.shape[0] * grid.shape[1]
        for i in range(len(ys) - 1):
            for j in range(len(zs) - 1):
                q = [idx[i, j], idx[i + 1, j], idx[i + 1, j + 1], idx[i, j + 1]]
                quads.append(np.array([q if sign > 0 else q[::-1]]))
    return _merge(np.vstack(verts), np.vstack(quads))


def _outward(vertices, faces):
    """The panels with their normals out of the hull (a positive enclosed volume)."""
    if enclosed_volume(vertices, faces) < 0:
        faces = faces[:, ::-1].copy()
    return vertices, faces


def _sides(rows):
    """Both sides' quads from the starboard stations ``rows`` (n_x + 1, n_pts, (x, y, z) with
    y the half breadth, z up): starboard is y < 0 in these axes (y to port)."""
    n_x, n_p = rows.shape[0] - 1, rows.shape[1]
    star = rows.copy()
    star[:, :, 1] *= -1.0  # the half section drawn at y >= 0 is starboard: y < 0
    port = rows.copy()
    verts = np.vstack([star.reshape(-1, 3), port.reshape(-1, 3)])
    faces = []
    for side, base in ((0, 0), (1, (n_x + 1) * n_p)):
        for i in range(n_x):
            for j in range(n_p - 1):
                a, b = base + i * n_p + j, base + (i + 1) * n_p + j
                q = [a, b, b + 1, a + 1] if side == 1 else [a, a + 1, b + 1, b]
                faces.append(q)
    return _merge(verts, np.array(faces))


def _merge(vertices, faces, tol: float = 1e-9):
    """Merge coincident vertices (the keel line, the stems) and drop panels of no area."""
    key = np.round(vertices / tol).astype(np.int64)
    _, first, inverse = np.unique(key, axis=0, return_index=True, return_inverse=True)
    inverse = inverse.ravel()
    new_faces = inverse[faces]
    kept = []
    for q in new_faces:
        unique = list(dict.fromkeys(q.tolist()))
        if len(unique) == 4:
            kept.append(unique)
        elif len(unique) == 3:
            kept.append(unique + [unique[-1]])  # a triangle, as Capytaine writes one
    verts = vertices[first]
    faces = np.array(kept)
    areas = panel_areas(verts, faces)
    return verts, faces[areas > 1e-12 * max(areas.max(), 1.0)]


def panel_areas(vertices, faces) -> np.ndarray:
    """Each panel's area (a quad as two triangles)."""
    p = vertices[faces]
    a = 0.5 * np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1)
    b = 0.5 * np.linalg.norm(np.cross(p[:, 2] - p[:, 0], p[:, 3] - p[:, 0]), axis=1)
    return a + b


def enclosed_volume(vertices, faces) -> float:
    """The volume below the waterline enclosed by the panels and the waterplane: the
    divergence theorem with the field (0, 0, z), whose flux through the waterplane z = 0 is
    zero, so the open waterplane needs no lid. Positive when the normals point out of the
    hull."""
    p = vertices[faces]
    total = 0.0
    for tri in ((0, 1, 2), (0, 2, 3)):
        a, b, c = p[:, tri[0]], p[:, tri[1]], p[:, tri[2]]
        n = 0.5 * np.cross(b - a, c - a)
        total += np.sum(n[:, 2] * (a[:, 2] + b[:, 2] + c[:, 2]) / 3.0)
    return float(total)


def check_closed(vertices, faces, name: str = "mesh") -> None:
    """Refuse a mesh that is not watertight below the waterline, or that reaches above it
    (``ValueError`` naming the mesh and what is wrong)."""
    if vertices.ndim != 2 or vertices.shape[1] != 3 or len(faces) == 0:
        raise ValueError(f"{name}: no panels")
    if np.max(vertices[:, 2]) > 1e-6 * max(np.ptp(vertices[:, 2]), 1.0):
        raise ValueError(
            f"{name}: panels above the waterline (z up to {np.max(vertices[:, 2]):.3g} m): "
            "give the wetted surface only, or a closed hull that the solver clips"
        )
    edges: dict = {}
    directed: dict = {}
    for q in faces:
        ids = list(dict.fromkeys(int(i) for i in q))
        for a, b in zip(ids, ids[1:] + ids[:1]):
            key = (min(a, b), max(a, b))
            edges[key] = edges.get(key, 0) + 1
            directed[(a, b)] = directed.get((a, b), 0) + 1
    z_top = 1e-6 * max(np.ptp(vertices[:, 2]), 1.0)
    bad = [
        e
        for e, count in edges.items()
        if count != 2
        and not (abs(vertices[e[0], 2]) <= z_top and abs(vertices[e[1], 2]) <= z_top and count == 1)
    ]
    if bad:
        a, b = bad[0]
        raise ValueError(
            f"{name}: not watertight below the waterline: {len(bad)} edge(s) not shared by "
            f"two panels, e.g. between {np.round(vertices[a], 3).tolist()} and "
            f"{np.round(vertices[b], 3).tolist()} m"
        )
    flipped = [e for e, count in directed.items() if count > 1]
    if flipped:
        a, b = flipped[0]
        raise ValueError(
            f"{name}: the panels' normals are not consistent: {len(flipped)} edge(s) run the "
            f"same way in two panels (one of them faces inward), e.g. between "
            f"{np.round(vertices[a], 3).tolist()} and {np.round(vertices[b], 3).tolist()} m"
        )
    volume = enclosed_volume(vertices, faces)
    if not volume > 0:
        raise ValueError(
            f"{name}: the panels enclose a volume of {volume:.4g} m^3: their normals must "
            "point out of the hull, into the water"
        )


def _mean(a, b, c, i, j):
    """The mean over each triangle (a, b, c) of x_i x_j (i, j in 0..2), or of x_i (j None),
    or of 1 (both None): exact for polynomials of degree 2."""
    if i is None:
        return np.ones(len(a))
    if j is None:
        return (a[:, i] + b[:, i] + c[:, i]) / 3.0
    return (
        a[:, i] * a[:, j]
        + b[:, i] * b[:, j]
        + c[:, i] * c[:, j]
        + 0.5 * (a[:, i] * b[:, j] + b[:, i] * a[:, j])
        + 0.5 * (a[:, i] * c[:, j] + c[:, i] * a[:, j])
        + 0.5 * (b[:, i] * c[:, j] + c[:, i] * b[:, j])
    ) / 6.0


def _flux_z(vertices, faces, i=None, j=None) -> float:
    """The flux through the wetted panels of the field (0, 0, q) with q = 1, x_i or x_i x_j."""
    p = vertices[faces]
    total = 0.0
    for tri in ((0, 1, 2), (0, 2, 3)):
        a, b, c = p[:, tri[0]], p[:, tri[1]], p[:, tri[2]]
        n = 0.5 * np.cross(b - a, c - a)
        total += np.sum(n[:, 2] * _mean(a, b, c, i, j))
    return float(total)


def waterplane_integral(vertices, faces, i=None, j=None) -> float:
    """The integral over the waterplane of 1, x_i or x_i x_j (i, j in (0, 1): x, y) from the
    wetted panels alone: a field (0, 0, q(x, y)) has no divergence, so its flux out of the
    closed surface (the panels and the waterplane, normal +z) is zero."""
    return -_flux_z(vertices, faces, i, j)


def centre_of_buoyancy(vertices, faces) -> np.ndarray:
    """The centroid of the volume under the waterplane: the fluxes of (0, 0, x z),
    (0, 0, y z) and (0, 0, z^2 / 2), whose divergences are x, y and z, over the volume
    (``enclosed_volume``); none crosses the waterplane z = 0."""
    volume = enclosed_volume(vertices, faces)
    return (
        np.array(
            [
                _flux_z(vertices, faces, 0, 2),
                _flux_z(vertices, faces, 1, 2),
                0.5 * _flux_z(vertices, faces, 2, 2),
            ]
        )
        / volume
    )


def hydrostatic_stiffness(vertices, faces, rho: float, g: float, z_g: float) -> np.ndarray:
    """The 6 x 6 hydrostatic and gravitational restoring matrix about the centre of gravity
    (0, 0, z_g) of a freely floating hull in equilibrium (its mass that of the displaced water,
    its centre of gravity above the centre of buoyancy), in these axes (z up) [N/m, N, N m]:

        C33 = rho g A_wp,                 C34 = C43 = rho g int y dA,
        C35 = C53 = -rho g int x dA,      C45 = C54 = -rho g int x y dA,
        C44 = rho g (int y^2 dA + V z_B) - m g z_G = rho g V GM_T,
        C55 = rho g (int x^2 dA + V z_B) - m g z_G = rho g V GM_L

    (Newman 1977, *Marine Hydrodynamics*, sec 6.16), with every waterplane integral from the
    panels (``waterplane_integral``) and the moments taken about the centre of gravity."""
    volume = enclosed_volume(vertices, faces)
    z_b = centre_of_buoyancy(vertices, faces)[2]
    c = np.zeros((6, 6))
    w = rho * g
    c[2, 2] = w * waterplane_integral(vertices, faces)
    c[2, 3] = c[3, 2] = w * waterplane_integral(vertices, faces, 1)
    c[2, 4] = c[4, 2] = -w * waterplane_integral(vertices, faces, 0)
    c[3, 4] = c[4, 3] = -w * waterplane_integral(vertices, faces, 0, 1)
    c[3, 3] = w * (waterplane_integral(vertices, faces, 1, 1) + volume * (z_b - z_g))
    c[4, 4] = w * (waterplane_integral(vertices, faces, 0, 0) + volume * (z_b - z_g))
    return c
