"""Carpal-wrist kinematics of the ship-motion platform (thesis ch 2; DESIGN.md section 5).

Model. Base frame B at the basal plate's centre, b3 up toward the distal plate. Three basal
revolute joints at radius b = R_b l (the base length) and azimuths 0, 120, 240 deg, each axis
tangent to that circle; straight legs of length l perpendicular to their axis, so leg i ends
at the midjoint M_i = P_i + l (cos a_i e_i + sin a_i b3), with e_i the joint's radial
direction and a_i the leg's angle above the base plane. Spherical midjoints. The distal half
is the mirror image of the basal half in the midplane through the three midjoints: the wrist
centre W = p_d b3 lies in it, its normal is n = (b3 + d3)/|b3 + d3|, d3 the deck normal and
p_d the plunge distance; the deck's origin is p_d (b3 + d3).

Inverse kinematics: leg i's midjoint must lie in the midplane, (M_i - W) . n = 0, which is
A cos a + B sin a = C with A = l e_i . n, B = l n . b3, C = p_d n . b3 - b e_i . n, solved in
closed form on the outward-leaning branch (a = atan2(B, A) - acos(C / sqrt(A^2 + B^2))).

Forward kinematics: by numerical closure of the three loops (basal leg, midjoint, distal leg
of the mirrored geometry, distal plate), nine equations in the deck's pose and the three
distal leg angles; ``forward_kinematics_midplane`` gives the same pose in closed form (the
plane through the three midjoints) and serves as the check.

The mirror symmetry fixes the deck's twist about its normal: the deck's axes are
H diag(1, 1, -1) with H = I - 2 n n^T, so a 3-2-1 rotation is reproduced in tilt but not in
heading (``twist_error``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from cranedrake._scalar import value_of as _value
from cranedrake.params import CarpalWrist

AZIMUTHS = np.radians([0.0, 120.0, 240.0])
_COS, _SIN = tuple(np.cos(AZIMUTHS)), tuple(np.sin(AZIMUTHS))


class OutsideWorkspace(ValueError):
    """No real leg angle puts the midjoint in the midplane: the pose is out of reach."""


def basal_geometry(wrist: CarpalWrist):
    """(P, e): joint positions (3x3, rows) and radial unit vectors (3x3, rows) in B."""
    e = np.column_stack([np.cos(AZIMUTHS), np.sin(AZIMUTHS), np.zeros(3)])
    return wrist.base_length * e, e


def home_leg_angle(wrist: CarpalWrist) -> float:
    """The leg angle at the home pose: sin(a) = R_d (outward branch)."""
    return float(np.arcsin(wrist.home_plunge_ratio))


def midplane_normal(deck_normal):
    """n = (b3 + d3) / |b3 + d3| (generic over floats and AutoDiffXd)."""
    d = np.asarray(deck_normal)
    s = np.array([d[0], d[1], d[2] + 1.0])
    return s / np.sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2])


def inverse_kinematics(deck_normal, plunge, wrist: CarpalWrist):
    """Basal leg angles (a_1, a_2, a_3) [rad] for a deck normal (unit 3-vector in B) and a
    plunge distance [m]. Raises ``OutsideWorkspace`` naming the leg when a pose is out of
    reach. Scalar-generic (floats or AutoDiffXd entries)."""
    n = midplane_normal(deck_normal)
    length, b = wrist.leg_length, wrist.base_length
    angles = []
    for i, eta in enumerate(AZIMUTHS):
        en = np.cos(eta) * n[0] + np.sin(eta) * n[1]
        A = length * en
        B = length * n[2]
        C = plunge * n[2] - b * en
        R = np.sqrt(A * A + B * B)
        ratio = C / R
        if not (-1.0 <= ratio <= 1.0):
            raise OutsideWorkspace(
                f"deck pose outside the workspace: leg {i + 1} cannot reach the midplane "
                f"(|C / sqrt(A^2 + B^2)| = {abs(_value(ratio)):.4f} > 1) for plunge "
                f"{_value(plunge):.4g} m and deck tilt "
                f"{np.degrees(np.arccos(_value(deck_normal[2]))):.2f} deg"
            )
        angles.append(np.arctan2(B, A) - np.arccos(ratio))
    return np.array(angles)


def midjoints(leg_angles, wrist: CarpalWrist) -> np.ndarray:
    """The three midjoints (rows) in B for basal leg angles: b e_i + l (cos a_i e_i +
    sin a_i b3)."""
    b, length = wrist.base_length, wrist.leg_length
    rows = []
    for i in range(3):
        a = float(leg_angles[i])
        r = b + length * math.cos(a)
        rows.append((r * _COS[i], r * _SIN[i], length * math.sin(a)))
    return np.array(rows)


@dataclass
class DeckPose:
    """The distal plate's pose in B."""

    rotation: np.ndarray  # columns: the deck's axes d1, d2, d3 in B
    origin: np.ndarray  # the deck's centre [m]
    plunge: float  # p_d [m]
    distal_leg_angles: np.ndarray | None = None

    @property
    def normal(self) -> np.ndarray:
        return self.rotation[:, 2]


def deck_rotation(deck_normal) -> np.ndarray:
    """The deck's axes (columns) that the mirror symmetry gives for a deck normal:
    (I - 2 n n^T) diag(1, 1, -1), n the midplane's normal (floats; written out, since the
    platform's deck motion calls it three times a millisecond)."""
    n = midplane_normal(np.asarray(deck_normal, dtype=float))
    n0, n1, n2 = float(n[0]), float(n[1]), float(n[2])
    return np.array(
        [
            [1.0 - 2.0 * n0 * n0, -2.0 * n0 * n1, 2.0 * n0 * n2],
            [-2.0 * n1 * n0, 1.0 - 2.0 * n1 * n1, 2.0 * n1 * n2],
            [-2.0 * n2 * n0, -2.0 * n2 * n1, -(1.0 - 2.0 * n2 * n2)],
        ]
    )


def forward_kinematics_midplane(leg_angles, wrist: CarpalWrist) -> DeckPose:
    """Closed-form forward kinematics: the midplane through the three midjoints (those of
    ``midjoints``), its normal n (upward), the deck's normal d3 = 2 n n_z - b3 and plunge
    p = m_1 . n / n_z (floats, written out: the platform's deck motion calls it three times a
    millisecond)."""
    m = midjoints(leg_angles, wrist)
    ux, uy, uz = m[1, 0] - m[0, 0], m[1, 1] - m[0, 1], m[1, 2] - m[0, 2]
    vx, vy, vz = m[2, 0] - m[0, 0], m[2, 1] - m[0, 1], m[2, 2] - m[0, 2]
    nx, ny, nz = uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx  # (m2 - m1) x (m3 - m1)
    size = math.sqrt(nx * nx + ny * ny + nz * nz)
    if nz < 0:
        size = -size
    nx, ny, nz = nx / size, ny / size, nz / size
    d3 = (2.0 * nx * nz, 2.0 * ny * nz, 2.0 * nz * nz - 1.0)
    plunge = float((m[0, 0] * nx + m[0, 1] * ny + m[0, 2] * nz) / nz)
    return DeckPose(
        rotation=deck_rotation(d3),
        origin=np.array([plunge * d3[0], plunge * d3[1], plunge * (1.0 + d3[2])]),
        plunge=plunge,
        distal_leg_angles=np.array(leg_angles, dtype=float),
    )


def _rotvec_to_matrix(v):
    theta = np.linalg.norm(v)
    if theta < 1e-14:
        k = np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])
        return np.eye(3) + k
    k = v / theta
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(theta) * K + (1 - np.cos(theta)) * K @ K


def closure_residual(unknowns, leg_angles, wrist: CarpalWrist) -> np.ndarray:
    """The nine loop-closure equations: basal midjoint minus distal midjoint, per leg.

    ``unknowns`` = (rotation vector of the deck (3), deck origin (3), distal leg angles (3)).
    The distal joints sit at the deck's azimuths 0, 120, 240 deg, radius b, their legs going
    down from the deck: M_i = D + R (b e_i + l (cos a'_i e_i - sin a'_i d3)).
    """
    rot = _rotvec_to_matrix(unknowns[0:3])
    origin = unknowns[3:6]
    distal = unknowns[6:9]
    P, e = basal_geometry(wrist)
    local = P + wrist.leg_length * (
        np.cos(distal)[:, None] * e - np.sin(distal)[:, None] * np.array([0, 0, 1.0])
    )
    m_distal = origin + local @ rot.T
    return (midjoints(leg_angles, wrist) - m_distal).ravel()


def forward_kinematics(
    leg_angles, wrist: CarpalWrist, guess: np.ndarray | None = None, tol: float = 1e-12
) -> DeckPose:
    """Deck pose from the basal leg angles by numerical closure (Newton on
    ``closure_residual``, finite-difference Jacobian), started from the home pose unless a
    ``guess`` of the nine unknowns is given."""
    if guess is None:
        a0 = home_leg_angle(wrist)
        guess = np.array([0, 0, 0, 0, 0, 2 * wrist.home_plunge, a0, a0, a0], dtype=float)
    x = np.array(guess, dtype=float)
    scale = wrist.leg_length
    for _ in range(50):
        f = closure_residual(x, leg_angles, wrist)
        if np.max(np.abs(f)) < tol * scale:
            break
        J = np.empty((9, 9))
        h = 1e-7
        for j in range(9):
            dx = np.zeros(9)
            dx[j] = h
            J[:, j] = (
                closure_residual(x + dx, leg_angles, wrist)
                - closure_residual(x - dx, leg_angles, wrist)
            ) / (2 * h)
        x = x - np.linalg.solve(J, f)
    else:
        raise RuntimeError(f"forward kinematics did not close for leg angles {leg_angles}")
    rot = _rotvec_to_matrix(x[0:3])
    origin = x[3:6]
    d3 = rot[:, 2]
    plunge = float(origin @ np.array([0, 0, 1.0]) / (1.0 + d3[2]))
    return DeckPose(rotation=rot, origin=origin, plunge=plunge, distal_leg_angles=x[6:9])


def twist_error(rotation_321: np.ndarray) -> float:
    """Heading error [rad] the wrist leaves for a 3-2-1 rotation R (eq 3.2, d = R b): the angle
    about d3 from the wrist's deck axes (same normal) to the asked-for ones."""
    desired = np.asarray(rotation_321, float).T  # columns: asked-for d1, d2, d3 in B
    achieved = deck_rotation(desired[:, 2])
    rel = achieved.T @ desired
    return float(np.arctan2(rel[1, 0], rel[0, 0]))


def max_tilt(
    wrist: CarpalWrist, plunge_ratio: float, azimuths: int = 72, tilt_max: float = np.radians(89.0)
) -> float:
    """The largest tilt of the deck normal [rad] reachable in every direction at a plunge
    distance of ``plunge_ratio`` leg lengths (bisection on the tilt; 0 if even level is out)."""
    plunge = plunge_ratio * wrist.leg_length

    def reachable(tilt):
        for az in np.linspace(0, 2 * np.pi, azimuths, endpoint=False):
            d3 = np.array([np.sin(tilt) * np.cos(az), np.sin(tilt) * np.sin(az), np.cos(tilt)])
            try:
                inverse_kinematics(d3, plunge, wrist)
            except OutsideWorkspace:
                return False
        return True

    if not reachable(0.0):
        return 0.0
    lo, hi = 0.0, tilt_max
    if reachable(hi):
        return hi
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if reachable(mid) else (lo, mid)
    return lo
