"""The wind and its force on the cargo (issue 28), written once: plain functions of scalars
(``np`` calls only) that run on floats, AutoDiffXd, numpy arrays and compiled (numba). The 3-D
plant (``systems.crane3d_plant.crane3d_terms``) and its lanes call ``cargo_air_force``;
``seas.wind`` realises the spectrum.

The offshore standards' wind (DNV-RP-C205 section 2.3, the NPD model, also ISO 19901-1 A.7):

* the one-hour mean at height z over the sea, from U_0 at 10 m (DNV-RP-C205 eq 2.16):
  U(z) = U_0 (1 + C ln(z / 10)), C = 5.73e-2 sqrt(1 + 0.148 U_0);
* the gusts' one-sided spectrum about it, the NPD (Froya) spectrum (DNV-RP-C205 2.3.6.5), in
  m^2/s^2 per Hz for f in Hz:
  S(f) = 320 (U_0 / 10)^2 (z / 10)^0.45 / (1 + f~^n)^(5 / (3 n)),
  f~ = 172 f (z / 10)^(2/3) (U_0 / 10)^(-3/4), n = 0.468;
* for comparison, the turbulence intensity the same model states (ISO 19901-1 A.7.3):
  I_u(z) = 0.06 (1 + 0.043 U_0) (z / 10)^(-0.22). The spectrum integrated over its band does
  not give exactly this intensity (``tests/test_wind.py`` measures the ratio): the two are
  separate fits of the Froya data, and the spectrum is the one realised here.
"""

from __future__ import annotations

import numpy as np

from cranedrake.physics.frames3d import X as _X
from cranedrake.physics.frames3d import Y, Z, add, dot, rot_y, scale, sub

FROYA_N = 0.468
#: ASSUMPTION: the relative air speed's regularisation [m/s]: |v| is taken as
#: sqrt(v . v + EPS^2), so that the quadratic drag is differentiable at rest (AutoDiffXd at a
#: still cargo in still air); the force it changes is below 1e-8 of a 1 m/s one's.
SPEED_EPSILON = 1e-4


def mean_wind_speed(u0, z):
    """U(z), the one-hour mean wind speed at height z [m] from U_0 at 10 m (module docstring)."""
    c = 5.73e-2 * np.sqrt(1.0 + 0.148 * u0)
    return u0 * (1.0 + c * np.log(z / 10.0))


def froya_spectrum(f, u0, z):
    """S(f) [m^2/s^2 / Hz], the NPD (Froya) spectrum of the longitudinal gusts at height z [m]
    for the one-hour mean U_0 [m/s] at 10 m, at the frequency f [Hz] (module docstring)."""
    n = FROYA_N
    ft = 172.0 * f * (z / 10.0) ** (2.0 / 3.0) * (u0 / 10.0) ** (-0.75)
    return 320.0 * (u0 / 10.0) ** 2 * (z / 10.0) ** 0.45 / (1.0 + ft**n) ** (5.0 / (3.0 * n))


def turbulence_intensity(u0, z):
    """I_u(z) of the NPD model (ISO 19901-1 A.7.3; module docstring)."""
    return 0.06 * (1.0 + 0.043 * u0) * (z / 10.0) ** (-0.22)


def wind_axes(heading, plane):
    """The unit vector the wind blows along in the crane's frame (x outboard along the crane's
    plane b = (cos plane, sin plane) of the ship's axes, y up, z = x × y: ``kinematics3d``,
    ``seas.ship_motion.crane_plane_matrix``), for a wind blowing toward ``heading`` [rad,
    relative to the ship as the seas' headings are counted (MSS): 0 toward the bow, pi/2
    toward starboard]: in the ship's axes (forward, starboard) it blows along
    d = (cos heading, sin heading), and the crane's z is (-sin plane, cos plane), so
    d = (cos(heading - plane), 0, sin(heading - plane)). Over the starboard side
    (plane = pi/2) a wind from starboard (heading 3 pi/2) blows inboard, -x."""
    return (np.cos(heading - plane), 0.0, np.sin(heading - plane))


def cargo_air_force(wind, v_cargo, chi, k_r, k_t, k_v):
    """The air's force on the cargo [N] (``params.wind.CargoDrag``): for the air's velocity
    relative to the cargo w = wind - v_cargo (the crane's frame) and the swing plane's heading
    ``chi`` (e_r = R_y(chi) x, e_t = R_y(chi) z: ``kinematics3d``),

        F = |w| (k_r (w . e_r) e_r + k_t (w . e_t) e_t + k_v (w . y) y),

    k = rho C_D A / 2 per axis, |w| regularised by ``SPEED_EPSILON``. Still air and k = 0 give
    exactly zero."""
    w = sub(wind, v_cargo)
    speed = np.sqrt(dot(w, w) + SPEED_EPSILON * SPEED_EPSILON)
    e_r, e_t = rot_y(chi, _X), rot_y(chi, Z)
    return scale(
        speed,
        add(scale(k_r * dot(w, e_r), e_r), scale(k_t * dot(w, e_t), e_t), scale(k_v * w[1], Y)),
    )
