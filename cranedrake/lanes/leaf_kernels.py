"""The 3-D crane's LeafSystems on doubles, compiled: the plant's accelerations
(``systems.crane3d_plant.crane3d_accelerations``) and the law's references
(``kinematics3d.swing_references``) and the strike monitor's geometry
(``kinematics3d.strike_geometry``), the same functions the Python path and the
lanes call, compiled by numba (cached on disk with the physics' stamp, ``stepping``) behind a
signature of arrays and scalars, so that a call from Python costs about 2 us of dispatch
instead of the ~150-300 us of the interpreted functions. AutoDiffXd (``Linearize``) runs the
Python functions.
"""

from __future__ import annotations

from cranedrake.lanes import crane3d as _registered  # noqa: F401  (the physics, registered)
from cranedrake.lanes.stepping import HAVE_NUMBA, jitable, numba
from cranedrake.physics.kinematics3d import strike_geometry, swing_references
from cranedrake.systems.crane3d_plant import crane3d_accelerations, ship_frame_of

jitable(ship_frame_of, crane3d_accelerations, strike_geometry)


def _motion(m):
    return (
        (m[0], m[1], m[2]),
        (m[3], m[4], m[5]),
        (m[6], m[7], m[8]),
        (m[9], m[10], m[11]),
        (m[12], m[13], m[14]),
        (m[15], m[16], m[17]),
    )


def _crane3d_derivatives(x, motion, hoist, slew_torque, luff_torque, p, wind):
    """(sigma'', beta'', theta'', phi_c'') at the state x (8), the ship's ``motion`` (18, in
    ``SHIP_PORTS`` order) and the air's velocity at the cargo ``wind`` (3)."""
    return crane3d_accelerations(
        (x[0], x[1], x[2], x[3]),
        (x[4], x[5], x[6], x[7]),
        _motion(motion),
        (hoist[0], hoist[1], hoist[2]),
        slew_torque,
        luff_torque,
        p,
        (wind[0], wind[1], wind[2]),
    )


def _swing_references(
    motion,
    l,
    slew_c,
    luff_c,
    delayed_in,
    delayed_out,
    k,
    k_s,
    slew_free,
    luff_free,
    d,
    phi,
    L,
    cancel_translation,
):
    """``swing_references`` on the ship of ``motion`` (as the law sees it), one array of 18."""
    return swing_references(
        ship_frame_of(_motion(motion)),
        l,
        (slew_c[0], slew_c[1], slew_c[2]),
        (luff_c[0], luff_c[1], luff_c[2]),
        (delayed_in[0], delayed_in[1], delayed_in[2]),
        (delayed_out[0], delayed_out[1], delayed_out[2]),
        k,
        k_s,
        slew_free,
        luff_free,
        d,
        phi,
        L,
        cancel_translation,
    )


def _strike_geometry(x, motion, l, d, phi, L):
    """``kinematics3d.strike_geometry`` at the plant's state x, the ship's ``motion`` (18)."""
    return strike_geometry(x[0], x[1], x[2], x[3], _motion(motion), l, d, phi, L)


if HAVE_NUMBA:
    jitable(_motion)
    crane3d_derivatives = numba.njit(cache=True)(_crane3d_derivatives)
    swing_references_kernel = numba.njit(cache=True)(_swing_references)
    strike_geometry_kernel = numba.njit(cache=True)(_strike_geometry)
else:  # pragma: no cover
    crane3d_derivatives = _crane3d_derivatives
    swing_references_kernel = _swing_references
    strike_geometry_kernel = _strike_geometry
