"""Maps over the delayed-feedback loop's parameters (thesis section 5.3, Figs 5.2, 5.3): the
damping of the rightmost root over a (k, tau) grid, the best delay for a gain, and the
stability boundaries of eqs 5.10, 5.11 in closed form. The roots themselves come from
``stability.delay_equation``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq, minimize_scalar

from cranedrake.stability.delay_equation import (
    POLISHED,
    _candidates,
    _check_delay,
    _check_gain,
    _check_plant,
    newton_polish,
    nodes_for,
    rightmost_root,
)

__all__ = [
    "DampingMap",
    "damping_map_spectral",
    "damping_map",
    "best_delay",
    "Branch",
    "stability_boundaries",
    "first_instability_delay",
]


@dataclass
class DampingMap:
    """Rightmost roots over a (k, tau) grid: arrays of shape (len(k), len(tau))."""

    k: np.ndarray
    tau: np.ndarray
    root: np.ndarray  # rightmost root (Im >= 0)

    @property
    def damping(self) -> np.ndarray:
        """-Re(s) of the rightmost root [1/s]: > 0 stable."""
        return -self.root.real

    @property
    def damping_ratio(self) -> np.ndarray:
        """zeta = -Re(s) / |s| of the rightmost root."""
        return -self.root.real / np.abs(self.root)


def damping_map_spectral(
    k_values, tau_values, omega0: float, mu: float, chunk: int = 2000
) -> DampingMap:
    """The rightmost root over a grid, vectorized: batched eigenvalues of the collocated
    generator at every point, then a batched Newton polish of the rightmost candidates. The
    delays are taken in groups, each with the nodes its largest delay needs (``nodes_for``).
    The reference for ``damping_map`` (continuation), which gives the same roots faster."""
    _check_plant(omega0, mu)
    k = _check_gain(np.atleast_1d(k_values)).ravel()
    tau = _check_delay(np.atleast_1d(tau_values), omega0).ravel()
    root = np.empty((k.size, tau.size), dtype=complex)
    order = np.argsort(tau)
    per_group = max(1, chunk // k.size)
    for g in range(0, tau.size, per_group):
        cols = order[g : g + per_group]
        nodes = nodes_for(tau[cols].max(), omega0)
        kk, tt = np.meshgrid(k, tau[cols], indexing="ij")
        root[:, cols] = _rightmost_batch(kk.ravel(), tt.ravel(), omega0, mu, nodes).reshape(
            kk.shape
        )
    return DampingMap(k=k, tau=tau, root=root)


def _top_distinct(roots, count):
    """Per row, the ``count`` distinct finite roots of largest real part (NaN-padded)."""
    roots = np.where(np.isfinite(roots), roots, np.nan)
    roots = np.where(roots.imag < 0, roots.conj(), roots)
    key = np.where(np.isfinite(roots), roots.real, -np.inf)
    order = np.argsort(-key, axis=1)
    roots = np.take_along_axis(roots, order, axis=1)
    close = np.abs(roots[:, :, None] - roots[:, None, :]) < 1e-8 * (1 + np.abs(roots[:, :, None]))
    earlier = np.tril(np.ones(close.shape[1:], dtype=bool), -1)
    duplicate = np.any(close & earlier, axis=2)
    roots = np.where(duplicate, np.nan, roots)
    key = np.where(np.isfinite(roots), roots.real, -np.inf)
    order = np.argsort(-key, axis=1)[:, :count]
    return np.take_along_axis(roots, order, axis=1)


def damping_map(
    k_values,
    tau_values,
    omega0: float,
    mu: float,
    tracked: int = 6,
    reseed: int = 40,
    chain: int = 3,
    progress=None,
) -> DampingMap:
    """The rightmost root over a (k, tau) grid (``DampingMap``), by continuation in tau: for every
    gain at once, the ``tracked``
    rightmost roots at one delay are Newton's starting points at the next, together with the
    neutral chain's analytic starts s ~ (ln|k| + i (2m + 1) pi) / tau for k > 0 (2 m pi for
    k < 0), m < ``chain``, which catch a chain root before it becomes rightmost; every
    ``reseed``-th delay the spectral method (``damping_map_spectral``'s) starts the tracked
    set afresh.
    The same rightmost roots as ``damping_map_spectral`` (to 1e-10; tested on grids and at
    random points) in about a tenth of the time. The delays are taken in increasing order;
    ``progress(done, total)``, if given, is called after each."""
    _check_plant(omega0, mu)
    k = _check_gain(np.atleast_1d(k_values)).ravel()
    tau = _check_delay(np.atleast_1d(tau_values), omega0).ravel()
    if not (int(reseed) >= 1 and int(tracked) >= 1 and int(chain) >= 0):
        raise ValueError(
            f"reseed and tracked must be >= 1 and chain >= 0; got {reseed!r}, "
            f"{tracked!r}, {chain!r}"
        )
    require_int = int(reseed)
    root = np.empty((k.size, tau.size), dtype=complex)
    m = np.arange(chain)
    with np.errstate(divide="ignore", invalid="ignore"):
        log_k = np.where(k != 0, np.log(np.abs(k)), np.nan)
    chain_phase = np.where(k[:, None] > 0, (2 * m[None, :] + 1) * np.pi, 2 * m[None, :] * np.pi)
    current = None
    for j, col in enumerate(np.argsort(tau)):
        t = tau[col]
        if j % require_int == 0:
            cand = _candidates(k, np.full(k.shape, t), omega0, mu, nodes_for(t, omega0))
            order = np.argsort(-np.where(np.isfinite(cand), cand.real, -np.inf), axis=1)
            starts = np.take_along_axis(cand, order[:, : max(tracked, POLISHED)], axis=1)
        else:
            starts = np.concatenate([current, (log_k[:, None] + 1j * chain_phase) / t], axis=1)
        roots, ok = newton_polish(
            np.where(np.isfinite(starts), starts, 0.0),
            k[:, None],
            t,
            omega0,
            mu,
            iterations=60 if j % require_int == 0 else 12,
        )
        current = _top_distinct(np.where(ok & np.isfinite(starts), roots, np.nan), tracked)
        best = current[:, 0]
        for i in np.nonzero(~np.isfinite(best))[0]:  # nothing converged: the full method
            best[i] = rightmost_root(k[i], t, omega0, mu)
        root[:, col] = best
        if progress is not None:
            progress(j + 1, tau.size)
    return DampingMap(k=k, tau=tau, root=root)


def _rightmost_batch(k, tau, omega0, mu, nodes):
    cand = _candidates(k, tau, omega0, mu, nodes)
    # Polish only the rightmost few: the collocation places the rightmost roots to a few
    # digits, so one of these converges to the rightmost root.
    order = np.argsort(-np.where(np.isfinite(cand), cand.real, -np.inf), axis=1)
    cand = np.take_along_axis(cand, order[:, :POLISHED], axis=1)
    roots, ok = newton_polish(
        np.where(np.isfinite(cand), cand, 0.0), k[:, None], tau[:, None], omega0, mu
    )
    ok &= np.isfinite(cand)
    best = np.argmax(np.where(ok, roots.real, -np.inf), axis=1)
    out = roots[np.arange(roots.shape[0]), best]
    for i in np.nonzero(~np.any(ok, axis=1))[0]:
        out[i] = rightmost_root(k[i], tau[i], omega0, mu, nodes=2 * nodes)
    return np.where(out.imag < 0, out.conj(), out)


def best_delay(
    k: float, omega0: float, mu: float, tau_max: float | None = None, samples: int = 400
) -> tuple[float, float]:
    """The tau in (0, tau_max] that maximizes the damping for the gain k (choose tau after k,
    section 5.3). Default tau_max: one period 2 pi / w0. Returns (tau, damping [1/s])."""
    _check_plant(omega0, mu)
    k = float(_check_gain(k))
    if k == 0.0:
        raise ValueError("gain k must be non-zero for the delay to matter")
    tau_max = 2 * np.pi / omega0 if tau_max is None else float(_check_delay(tau_max, omega0))
    grid = np.linspace(tau_max / samples, tau_max, samples)
    damping = damping_map([k], grid, omega0, mu).damping[0]
    i = int(np.argmax(damping))
    lo, hi = grid[max(i - 1, 0)], grid[min(i + 1, samples - 1)]

    # Refine between the neighbours of the best sample with bounded Brent (the damping is
    # continuous in tau; it may have a kink where two roots swap places, which it tolerates).
    found = minimize_scalar(
        lambda t: rightmost_root(k, t, omega0, mu).real,
        bounds=(lo, hi),
        method="bounded",
        options={"xatol": 1e-10 * tau_max},
    )
    return float(found.x), -float(found.fun)


@dataclass
class Branch:
    """One transition curve (sigma = 0): delays, gains and crossing frequencies."""

    tau: np.ndarray
    k: np.ndarray
    omega: np.ndarray


def stability_boundaries(
    omega0: float, mu: float, tau_max: float, k_max: float = 0.999, points: int = 4000
) -> list[Branch]:
    """Every transition curve of eqs 5.10-5.11 with 0 < tau <= tau_max and |k| <= k_max.

    Parametrized by the crossing frequency w: k e^{-i w tau} = Z(w) = -1 + w0^2/(w^2 - 2 i mu w)
    gives k = +-|Z(w)| and tau = (2 pi m - arg(Z/k)) / w for each integer m (the phase unwrapped
    along w so that each branch is continuous).
    """
    _check_plant(omega0, mu)
    tau_max = float(_check_delay(tau_max))
    if not 0 < k_max < 1:
        raise ValueError(f"k_max must be in (0, 1); got {k_max!r}")
    # |Z(w)| <= k_max holds only between w0 / sqrt(1 + k_max) and w0 / sqrt(1 - k_max)
    # (exactly for mu = 0, where Z = w0^2 / w^2 - 1; damping narrows the band), so that range,
    # with a margin, holds every branch.
    w_lo = omega0 / math.sqrt(1.0 + k_max) * 0.99
    w_hi = omega0 / math.sqrt(1.0 - k_max) * 1.01
    w = np.geomspace(w_lo, w_hi, points)
    z = -1.0 + omega0 * omega0 / (w * w - 2j * mu * w)
    branches: list[Branch] = []
    for sign in (1.0, -1.0):
        k = sign * np.abs(z)
        phase = np.unwrap(np.angle(z / k))
        m_max = int(np.ceil((w_hi * tau_max + np.max(np.abs(phase))) / (2 * np.pi))) + 1
        for m in range(-m_max, m_max + 1):
            tau = (2 * np.pi * m - phase) / w
            ok = (tau > 0) & (tau <= tau_max) & (np.abs(k) <= k_max)
            if not np.any(ok):
                continue
            # Split into contiguous pieces.
            idx = np.nonzero(ok)[0]
            cuts = np.nonzero(np.diff(idx) > 1)[0] + 1
            for piece in np.split(idx, cuts):
                if piece.size >= 2:
                    branches.append(Branch(tau=tau[piece], k=k[piece], omega=w[piece]))
    return branches


def first_instability_delay(
    k: float, omega0: float, mu: float, tau_max: float, samples: int = 2000
) -> float:
    """The smallest tau in (0, tau_max] at which the loop with gain k is unstable (its
    rightmost root has Re s > 0), so that it agrees with ``rightmost_root`` everywhere.

    The rightmost root's real part is evaluated on a grid of ``samples`` delays together with
    the delays where a transition curve (eqs 5.10, 5.11) crosses k (so that no unstable
    window between grid points is missed), and the first sign change is refined by Brent's
    method. Returns 0.0 when the loop is unstable for every small delay (k < 0 with damping
    mu = 0, for instance: the delayed acceleration then acts as negative damping). Raises
    ``ValueError`` if the loop stays stable on (0, tau_max].
    """
    _check_plant(omega0, mu)
    k = float(_check_gain(k))
    tau_max = float(_check_delay(tau_max, omega0))
    if k == 0.0:
        if mu > 0:
            raise ValueError(f"the loop with k = 0 stays stable for tau in (0, {tau_max}]")
        raise ValueError("with k = 0 and mu = 0 the pendulum is marginally stable for every tau")
    crossings = []
    k_max = min(0.5 * (1.0 + abs(k)), abs(k) + 0.5)
    for br in stability_boundaries(omega0, mu, tau_max, k_max=k_max):
        diff = br.k - k
        idx = np.nonzero(np.sign(diff[:-1]) * np.sign(diff[1:]) <= 0)[0]
        for i in idx:
            if diff[i] != diff[i + 1]:
                f = diff[i] / (diff[i] - diff[i + 1])
                crossings.append(br.tau[i] + f * (br.tau[i + 1] - br.tau[i]))
    tiny = tau_max / (100.0 * samples)
    grid = np.unique(
        np.concatenate(
            [
                [tiny],
                np.linspace(tau_max / samples, tau_max, samples),
                [
                    c * (1 + e)
                    for c in crossings
                    for e in (-1e-6, 1e-6)
                    if tiny < c * (1 + e) <= tau_max
                ],
            ]
        )
    )
    sigma = -damping_map([k], grid, omega0, mu).damping[0]
    unstable = np.nonzero(sigma > 0)[0]
    if unstable.size == 0:
        raise ValueError(f"the loop with k = {k} stays stable for tau in (0, {tau_max}]")
    first = unstable[0]
    if first == 0:
        return 0.0

    def real_part(tau):
        return rightmost_root(k, tau, omega0, mu).real

    return float(brentq(real_part, grid[first - 1], grid[first], xtol=1e-12 * grid[first]))
