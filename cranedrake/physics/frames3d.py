"""Vectors and frames in three dimensions, scalar-generic (float, AutoDiffXd, symbolic Expression,
arrays over lanes, numba): 3-vector algebra on tuples, the three elementary rotations, and the
ship's frame from its six motions with their rates and accelerations (``ShipFrame``), in the
crane's axes (x horizontal and outboard, y up, z = x × y). ``kinematics3d`` builds the crane on
them; its module docstring states the conventions."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from cranedrake.physics.kinematics import STILL

#: The crane frame's unit vectors: outboard, up, and x × y.
X, Y, Z = (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)


def add(a, b, c=None, d=None, e=None):
    """a + b (+ c + d + e), summed left to right (optional terms, not *args, so that numba
    compiles it: its dead-branch pruning drops the absent ones)."""
    x, y, z = a[0] + b[0], a[1] + b[1], a[2] + b[2]
    if c is not None:
        x, y, z = x + c[0], y + c[1], z + c[2]
    if d is not None:
        x, y, z = x + d[0], y + d[1], z + d[2]
    if e is not None:
        x, y, z = x + e[0], y + e[1], z + e[2]
    return (x, y, z)


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def scale(k, a):
    return (k * a[0], k * a[1], k * a[2])


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def rot_x(angle, v):
    c, s = np.cos(angle), np.sin(angle)
    return (v[0], c * v[1] - s * v[2], s * v[1] + c * v[2])


def rot_y(angle, v):
    c, s = np.cos(angle), np.sin(angle)
    return (c * v[0] + s * v[2], v[1], -s * v[0] + c * v[2])


def rot_z(angle, v):
    c, s = np.cos(angle), np.sin(angle)
    return (c * v[0] - s * v[1], s * v[0] + c * v[1], v[2])


class ShipFrame(NamedTuple):
    """The ship's attitude and station motion at one instant (``ship_frame``): angles alpha,
    pitch and psi = -yaw, the angular velocity ``omega`` and acceleration ``omega_dot`` (crane
    axes), R's ``columns``, and the station's motion ``r``, ``v``, ``a``. A NamedTuple of
    tuples with free functions (``rotate``, ``ship_point``), so that it is built and read
    inside the compiled batch kernel too."""

    alpha: object
    pitch: object
    psi: object
    omega: tuple
    omega_dot: tuple
    columns: tuple
    r: tuple
    v: tuple
    a: tuple


def ship_frame(roll, pitch, yaw, surge, sway, heave) -> ShipFrame:
    """The ``ShipFrame`` of the module docstring. ``roll`` (alpha), ``pitch``, ``yaw``,
    ``surge``, ``sway``, ``heave``: [value, rate, acceleration] triples in the crane's
    convention (``seas.to_crane_plane``); omega and omega_dot from the Euler rates by the chain
    rule."""
    psi = -yaw[0]  # about +y (up)
    psi_d, psi_dd = -yaw[1], -yaw[2]
    e2 = rot_y(psi, X)  # the pitch axis after the yaw
    e3 = rot_y(psi, rot_x(pitch[0], Z))  # the roll axis after yaw and pitch
    w12 = add(scale(psi_d, Y), scale(pitch[1], e2))
    omega = add(w12, scale(roll[1], e3))
    omega_dot = add(
        scale(psi_dd, Y),
        scale(pitch[2], e2),
        scale(pitch[1], cross(scale(psi_d, Y), e2)),
        scale(roll[2], e3),
        scale(roll[1], cross(w12, e3)),
    )
    columns = (
        rot_y(psi, rot_x(pitch[0], rot_z(roll[0], X))),
        rot_y(psi, rot_x(pitch[0], rot_z(roll[0], Y))),
        rot_y(psi, rot_x(pitch[0], rot_z(roll[0], Z))),
    )
    return ShipFrame(
        roll[0],
        pitch[0],
        psi,
        omega,
        omega_dot,
        columns,
        (sway[0], heave[0], -surge[0]),
        (sway[1], heave[1], -surge[1]),
        (sway[2], heave[2], -surge[2]),
    )


def level_ship() -> ShipFrame:
    """The ship at rest, level."""
    return ship_frame(STILL, STILL, STILL, STILL, STILL, STILL)


def rotate(ship: ShipFrame, v):
    """R v: a vector of the ship's axes in the crane's (inertial) axes."""
    cx, cy, cz = ship.columns
    return (
        cx[0] * v[0] + cy[0] * v[1] + cz[0] * v[2],
        cx[1] * v[0] + cy[1] * v[1] + cz[1] * v[2],
        cx[2] * v[0] + cy[2] * v[1] + cz[2] * v[2],
    )


def ship_point(ship: ShipFrame, offset):
    """Position, velocity and acceleration of the ship's point at ``offset`` from S (ship
    axes): r = r_S + R o, v = v_S + w x R o, a = a_S + w' x R o + w x (w x R o)."""
    ro = rotate(ship, offset)
    w = ship.omega
    wro = cross(w, ro)
    return (
        add(ship.r, ro),
        add(ship.v, wro),
        add(ship.a, cross(ship.omega_dot, ro), cross(w, wro)),
    )
