"""Wave spectra by significant wave height and peak period, and directional spreading.

Spectra are one-sided, in rad/s: S(w) [m^2 s / rad], with m0 = int S dw and the significant
wave height Hs = 4 sqrt(m0). (A spectrum in Hz is S(f) = 2 pi S(w).)

* ``pierson_moskowitz``: the two-parameter (ITTC / Bretschneider) form,
  S(w) = 5/16 Hs^2 wp^4 w^-5 exp(-5/4 (wp / w)^4), wp = 2 pi / Tp, whose m0 is Hs^2 / 16
  exactly.
* ``jonswap``: the same shape times the peak enhancement gamma^r, r = exp(-(w - wp)^2 /
  (2 sigma^2 wp^2)), sigma = sigma_a below wp and sigma_b above, normalised numerically so that
  its m0 gives exactly the asked Hs (the usual closed-form factor 1 - 0.287 ln gamma is only
  approximate). The normalisation depends on gamma and the widths alone (both factors are
  functions of w / wp): it is integrated once per (gamma, sigma_a, sigma_b).
* ``spreading``: cos-2s directional spreading D(b) = G(s) cos^(2s)(b / 2), |b| <= pi, with
  G(s) = 2^(2s-1) Gamma(s+1)^2 / (pi Gamma(2s+1)) evaluated through log-gamma so that large s
  (a narrow spread) gives no overflow or NaN; a long-crested sea is ``s = None`` (all energy
  at the main direction), handled as its own case.
"""

from __future__ import annotations

import functools
import math

import numpy as np
from scipy.integrate import quad
from scipy.special import gammaln

from cranedrake.params import require

SPECTRA = ("jonswap", "pierson_moskowitz")


def _check(hs, tp):
    require(math.isfinite(hs) and 0 < hs <= 30.0, "hs", "a significant height in (0, 30] m", hs)
    require(math.isfinite(tp) and 1.0 <= tp <= 30.0, "tp", "a peak period in [1, 30] s", tp)


def pierson_moskowitz(omega, hs: float, tp: float):
    """The two-parameter Pierson-Moskowitz (Bretschneider) spectrum S(w) [m^2 s/rad]."""
    _check(hs, tp)
    w = np.asarray(omega, dtype=float)
    wp = 2 * np.pi / tp
    with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
        s = 5.0 / 16.0 * hs**2 * wp**4 / w**5 * np.exp(-1.25 * (wp / w) ** 4)
    return np.where(w > 0, s, 0.0)


def _peak_enhancement(w, wp, gamma, sigma_a, sigma_b):
    sigma = np.where(w <= wp, sigma_a, sigma_b)
    return gamma ** np.exp(-((w - wp) ** 2) / (2 * sigma**2 * wp**2))


def jonswap(
    omega, hs: float, tp: float, gamma: float = 3.3, sigma_a: float = 0.07, sigma_b: float = 0.09
):
    """The JONSWAP spectrum S(w) [m^2 s/rad], normalised so that 4 sqrt(m0) = hs exactly."""
    _check(hs, tp)
    require(math.isfinite(gamma) and 1.0 <= gamma <= 10.0, "gamma", "in [1, 10]", gamma)
    for name, v in (("sigma_a", sigma_a), ("sigma_b", sigma_b)):
        require(math.isfinite(v) and 0 < v < 1, name, "in (0, 1)", v)
    w = np.asarray(omega, dtype=float)
    shape = pierson_moskowitz(w, hs, tp) * _peak_enhancement(w, 2 * np.pi / tp, gamma, sigma_a,
                                                             sigma_b)  # fmt: skip
    return shape / _enhanced_m0(float(gamma), float(sigma_a), float(sigma_b))


@functools.lru_cache(maxsize=256)
def _enhanced_m0(gamma: float, sigma_a: float, sigma_b: float) -> float:
    """m0 of Pierson-Moskowitz's shape times the peak enhancement over m0 of the shape alone
    (Hs^2 / 16): a number of gamma and the widths alone, since both are functions of w / wp.
    Integrated once per (gamma, sigma_a, sigma_b) at wp = 1 rad/s and Hs = 4 m (m0 = 1)."""

    def shape(w):
        return pierson_moskowitz(w, 4.0, 2 * np.pi) * _peak_enhancement(
            w, 1.0, gamma, sigma_a, sigma_b
        )

    return (
        quad(shape, 0.0, 1.0, limit=200)[0]
        + quad(shape, 1.0, 3.0, limit=200)[0]
        + quad(shape, 3.0, np.inf, limit=200)[0]
    )


def spectrum(name: str, omega, hs: float, tp: float, gamma: float = 3.3):
    """``jonswap`` or ``pierson_moskowitz`` by name."""
    if name == "jonswap":
        return jonswap(omega, hs, tp, gamma)
    if name == "pierson_moskowitz":
        return pierson_moskowitz(omega, hs, tp)
    raise ValueError(f"spectrum must be one of {' | '.join(SPECTRA)}; got {name!r}")


def spreading(relative_direction, s: float | None):
    """cos-2s spreading D(b) [1/rad] at directions b relative to the main one (|b| <= pi);
    integrates to 1 over (-pi, pi]. ``s=None`` is a long-crested sea: refused here, since its
    D is a delta (``waves.realise`` puts every component on the main direction)."""
    if s is None:
        raise ValueError("a long-crested sea (s = None) has no spreading function")
    require(math.isfinite(s) and s > 0, "spreading s", "> 0 (or None: long-crested)", s)
    b = np.asarray(relative_direction, dtype=float)
    log_g = (
        (2 * s - 1) * math.log(2.0) + 2 * gammaln(s + 1) - math.log(math.pi) - gammaln(2 * s + 1)
    )
    c = np.abs(np.cos(b / 2))
    with np.errstate(divide="ignore"):
        d = np.exp(log_g + 2 * s * np.log(c))
    return np.where(np.abs(b) <= np.pi, d, 0.0)


def moment(omega, s, order: int = 0) -> float:
    """The spectral moment m_n = int w^n S(w) dw of sampled values (trapezoid rule)."""
    w = np.asarray(omega, dtype=float)
    return float(np.trapezoid(w**order * np.asarray(s, dtype=float), w))
