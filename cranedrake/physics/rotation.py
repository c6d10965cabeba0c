"""Ship (deck) orientation: 3-2-1 Euler angles, the rotation matrix of eq 3.2 and the rate
kinematics of eqs 3.7-3.8 (thesis section 3.2).

Angles are passed as (phi, theta, psi) = (roll, pitch, yaw). The rotation matrix R of eq 3.2
maps the earth-fixed base vectors to the body's: d = R b, so its rows are d1, d2, d3 in B
components and a body-fixed vector with body components v has B components R^T v.
Scalar-generic (numpy functions): runs on floats and AutoDiffXd.
"""

from __future__ import annotations

import numpy as np


def rotation_matrix(phi, theta, psi):
    """R of eq 3.2 (d = R b), as a 3x3 array."""
    cf, sf = np.cos(phi), np.sin(phi)
    ct, st = np.cos(theta), np.sin(theta)
    cp, sp = np.cos(psi), np.sin(psi)
    return np.array(
        [
            [ct * cp, ct * sp, -st],
            [cp * st * sf - cf * sp, cf * cp + st * sf * sp, ct * sf],
            [cf * cp * st + sf * sp, -cp * sf + cf * st * sp, ct * cf],
        ]
    )


def euler_rates(phi, theta, psi, p, q, r):
    """(phi', theta', psi') from the body rates (p, q, r), eq 3.8.

    psi'   = (q sin(phi) + r cos(phi)) / cos(theta)
    theta' =  q cos(phi) - r sin(phi)
    phi'   =  p + (q sin(phi) + r cos(phi)) tan(theta)
    """
    sf, cf = np.sin(phi), np.cos(phi)
    ct = np.cos(theta)
    a = q * sf + r * cf
    return p + a * np.sin(theta) / ct, q * cf - r * sf, a / ct


def body_rates(phi, theta, psi, phi_dot, theta_dot, psi_dot):
    """(p, q, r) from the Euler-angle rates, eq 3.7 (the inverse of ``euler_rates``)."""
    sf, cf = np.sin(phi), np.cos(phi)
    st, ct = np.sin(theta), np.cos(theta)
    return (
        phi_dot - psi_dot * st,
        psi_dot * sf * ct + theta_dot * cf,
        psi_dot * cf * ct - theta_dot * sf,
    )
