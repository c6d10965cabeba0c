"""The relative-motion predictor of the landing routine (issue 28): a linear autoregressive
model fitted to the measured relative motion of the deck and the cargo, run forward.

**Which predictor, and why.** The relative heave between a lighter's deck and the hook is a
narrow-banded Gaussian process (the sea's, through two RAOs: ``seas.two_vessels``). For such a
process the best linear predictor from its past is the Wiener-Kolmogorov one; an
autoregressive model of order p fitted by least squares to a window of samples is its
finite-data estimate, needs no model of the ships, and adapts as the sea changes (it is the
usual choice for deck-motion prediction in ship-to-ship transfer and helicopter landing
studies). A sum of m sinusoids is an AR(2 m) process exactly, so the fit is exact on the
thesis's harmonic sea.

``fit(history, order)``: the coefficients a of x_n = sum_k a_k x_{n-k} (k = 1..p) minimising the
one-step error over the window. ``predict(history, a, steps)``: the model run ``steps`` samples
forward from the window's end. ``ideal_error(covariance, order, steps)``: the mean-square error
of the best linear predictor from as many samples, built on a known autocovariance: the
yardstick the tests hold a fitted predictor to.

Horizon: the routine predicts over the time it needs to reach the deck from its hover height
(``LandingRoutine``; seconds, a fraction of the sea's period): the error grows with the
horizon as the process's memory fades, ``ideal_error`` says by how much.
"""

from __future__ import annotations

import math

import numpy as np

from cranedrake.lanes.stepping import jitable
from cranedrake.params import require


def _record(history) -> np.ndarray:
    x = np.asarray(history, dtype=float)
    require(x.ndim == 1 and np.all(np.isfinite(x)), "history", "a finite 1-D record", x.shape)
    return x


def ar_fit(x, order):
    """``fit`` without its checks: plain loops and a least-squares solve, so that numba
    compiles it into the landing lanes (``lanes.landing``)."""
    rows = x.shape[0] - order
    past = np.empty((rows, order))
    target = np.empty(rows)
    for n in range(rows):
        for k in range(order):
            past[n, k] = x[n + order - 1 - k]  # x_{n-1} ... x_{n-p}
        target[n] = x[n + order]
    return np.linalg.lstsq(past, target)[0]


def ar_predict(x, a, steps):
    """``predict`` without its checks (``ar_fit``'s reason)."""
    order = a.shape[0]
    buf = np.empty(order + steps)
    for k in range(order):
        buf[k] = x[x.shape[0] - order + k]  # oldest first
    for n in range(steps):
        nxt = 0.0
        for k in range(order):
            nxt += a[k] * buf[order + n - 1 - k]
        buf[order + n] = nxt
    return buf[order:].copy()


jitable(ar_fit, ar_predict)


def fit(history, order: int) -> np.ndarray:
    """The least-squares AR(``order``) coefficients of the record ``history`` (module
    docstring): a[k - 1] multiplies x_{n-k}."""
    x = _record(history)
    require(
        isinstance(order, int) and 1 <= order <= (x.size - 1) // 2,
        "order",
        f"an integer in [1, {(x.size - 1) // 2}] (at most half the window)",
        order,
    )
    return ar_fit(x, order)


def predict(history, coefficients, steps: int) -> np.ndarray:
    """The next ``steps`` samples after ``history`` by the AR model ``coefficients``."""
    a = np.asarray(coefficients, dtype=float)
    x = _record(history)
    require(x.size >= a.size, "history", f"at least the model's {a.size} samples", x.size)
    require(isinstance(steps, int) and steps >= 1, "steps", "an integer >= 1", steps)
    return ar_predict(x, a, steps)


def ideal_error(covariance, order: int, steps: int) -> float:
    """The mean-square error of the best linear predictor of the sample ``steps`` ahead from
    the last ``order`` samples, built on the known autocovariance ``covariance`` [R_0, R_1,
    ...] (at least order + steps lags): e = R_0 - r^T R^{-1} r, R the order x order Toeplitz
    matrix of R_|i-j| and r = (R_steps, ..., R_{steps + order - 1}). No predictor from those
    samples does better, the fitted AR model run forward included: the yardstick."""
    r = np.asarray(covariance, dtype=float)
    require(r.size >= order + steps, "covariance", f"at least {order + steps} lags", r.size)
    big = np.array([[r[abs(i - j)] for j in range(order)] for i in range(order)])
    rhs = r[steps : steps + order]
    return float(r[0] - rhs @ np.linalg.solve(big, rhs))


def covariance_of_spectrum(omega, density, lags_s) -> np.ndarray:
    """R(tau) = int S(w) cos(w tau) dw of a one-sided spectrum (trapezoid on ``omega``)."""
    w = np.asarray(omega, dtype=float)
    s = np.asarray(density, dtype=float)
    return np.array([np.trapezoid(s * np.cos(w * tau), w) for tau in lags_s])


def sample_count(horizon_s: float, sample_period: float) -> int:
    """The whole number of samples that covers ``horizon_s``."""
    require(math.isfinite(horizon_s) and horizon_s > 0, "horizon_s", "> 0 s", horizon_s)
    return max(1, int(math.ceil(horizon_s / sample_period - 1e-9)))
