"""Linear stability and damping of the delayed-feedback loop (thesis section 5.3).

With the boom tip following the law exactly, eq 5.5 linearizes to eq 5.6,

    theta'' + 2 mu theta' + w0^2 theta + k (theta''(t - tau) + 2 mu theta'(t - tau)) = 0,

whose characteristic function is

    Delta(s) = (s^2 + 2 mu s) (1 + k e^{-s tau}) + w0^2,            w0 = sqrt(g / l).

The delayed term carries theta'': eq 5.6 is a *neutral* delay equation. Besides the branch
that continues from the pendulum's roots +-i w0 at k = 0, it has a chain of roots that
approaches Re s = ln|k| / tau from the right as |Im s| grows; for |k| >= 1 that chain reaches
Re s >= 0 and the loop is not strongly stable. At larger k the chain's first roots can be
the rightmost ones, which caps the damping any tau can give at about -ln|k| / tau.

Roots are found by a spectral method: Chebyshev collocation of the infinitesimal generator of
the neutral equation (Breda, Maset and Vermiglio's method, with the neutral splicing condition)
gives approximations of every root in a region that grows with the number of nodes; Newton's
method on Delta polishes each to round-off. The damping is minus the real part of the
rightmost root.

Stability boundaries (eqs 5.10, 5.11: sigma = 0) are computed in closed form: Delta(i w) = 0
is k e^{-i w tau} = Z(w) := -1 + w0^2 / (w^2 - 2 i mu w), so each w > 0 gives |k| = |Z(w)|
and tau = (2 pi m - arg(Z / k)) / w for every integer m: all the branches, at once.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq, minimize_scalar

#: |s tau| up to RESOLVED * nodes counts as resolved by the collocation.
RESOLVED = 0.8
#: Candidates per grid point that ``damping_map`` polishes (the rightmost ones).
POLISHED = 4
#: The longest delay the spectral method takes, in pendulum periods: its matrices grow with
#: tau / T (about 24 nodes per period), and a delay of many periods is of no use as a damper
#: (the charts of Figs 5.2, 5.3 end at 2 T). At 50 T the matrices are about 1200 x 1200.
MAX_DELAY_PERIODS = 50.0


# ---------------------------------------------------------------------------------------
# Validation
# ---------------------------------------------------------------------------------------

def _check_plant(omega0, mu):
    if not (np.isfinite(omega0) and omega0 > 0):
        raise ValueError(f"omega0 must be > 0 rad/s (w0 = sqrt(g / l) with l > 0); got {omega0!r}")
    if not (np.isfinite(mu) and mu >= 0):
        raise ValueError(f"mu must be finite and >= 0 1/s; got {mu!r}")


def _check_gain(k):
    k = np.asarray(k, dtype=float)
    if k.size == 0:
        raise ValueError("k must hold at least one gain")
    if not np.all(np.isfinite(k)) or np.any(np.abs(k) >= 1):
        bad = k[~(np.abs(k) < 1)]
        raise ValueError(
            f"gain k must be in (-1, 1); got {bad.ravel()[:3].tolist()}: for |k| >= 1 the "
            "neutral loop is not strongly stable (its root chain reaches Re s = ln|k| / tau >= 0)")
    return k


def _check_delay(tau, omega0=None):
    tau = np.asarray(tau, dtype=float)
    if tau.size == 0:
        raise ValueError("tau must hold at least one delay")
    if not np.all(np.isfinite(tau)) or np.any(tau <= 0):
        raise ValueError(f"delay tau must be > 0 s; got {tau[~(tau > 0)].ravel()[:3].tolist()}")
    if omega0 is not None:
        limit = MAX_DELAY_PERIODS * 2 * np.pi / omega0
        if np.any(tau > limit):
            raise ValueError(
                f"delay tau must be at most {MAX_DELAY_PERIODS:g} pendulum periods ({limit:.6g} s "
                f"here); got {tau[tau > limit].ravel()[:3].tolist()} s. The spectral method's "
                "matrices grow with tau / T; raise stability.MAX_DELAY_PERIODS to go further")
    return tau


def omega0_from_length(length: float, gravity: float) -> float:
    """w0 = sqrt(g / l) [rad/s], refusing l <= 0."""
    if not (np.isfinite(length) and length > 0):
        raise ValueError(f"cable length l must be > 0 m; got {length!r}")
    if not (np.isfinite(gravity) and gravity > 0):
        raise ValueError(f"gravity g must be > 0 m/s^2; got {gravity!r}")
    return math.sqrt(gravity / length)


# ---------------------------------------------------------------------------------------
# The characteristic function
# ---------------------------------------------------------------------------------------

def characteristic_and_derivative(s, k, tau, omega0, mu):
    """Delta(s) = (s^2 + 2 mu s)(1 + k e^{-s tau}) + w0^2 (eq 5.6) and d Delta / ds, from one
    exponential; broadcasts over arrays."""
    s = np.asarray(s, dtype=complex)
    e = k * np.exp(-s * tau)
    p = s * s + 2.0 * mu * s
    return p * (1.0 + e) + omega0 * omega0, (2.0 * s + 2.0 * mu) * (1.0 + e) - tau * e * p


def characteristic(s, k, tau, omega0, mu):
    """Delta(s) of eq 5.6 (``characteristic_and_derivative``)."""
    return characteristic_and_derivative(s, k, tau, omega0, mu)[0]


def characteristic_derivative(s, k, tau, omega0, mu):
    """d Delta / ds."""
    return characteristic_and_derivative(s, k, tau, omega0, mu)[1]


def characteristic_residual(s, k, tau, omega0, mu):
    """|Delta(s)| relative to the size of its terms, |s^2 + 2 mu s| (1 + |k e^{-s tau}|) + w0^2."""
    s = np.asarray(s, dtype=complex)
    p = np.abs(s * s + 2.0 * mu * s)
    scale = p * (1.0 + np.abs(k * np.exp(-s * tau))) + omega0 * omega0
    return np.abs(characteristic(s, k, tau, omega0, mu)) / scale


def newton_polish(s, k, tau, omega0, mu, iterations: int = 60, tol: float = 1e-14):
    """Newton's method on Delta from the starting points ``s`` (any shape; k, tau broadcast).

    Returns (roots, converged): converged where the relative residual fell below 1e-11.
    """
    s = np.array(s, dtype=complex)
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        for _ in range(iterations):
            f, df = characteristic_and_derivative(s, k, tau, omega0, mu)
            step = np.where(df != 0, f / df, 0.0)
            step = np.where(np.isfinite(step), step, 0.0)
            s = s - step
            if np.all(np.abs(step) <= tol * (1.0 + np.abs(s))):
                break
        converged = np.isfinite(s) & (characteristic_residual(s, k, tau, omega0, mu) < 1e-11)
    return s, converged


# ---------------------------------------------------------------------------------------
# Spectral discretization
# ---------------------------------------------------------------------------------------

def _chebyshev(n: int):
    """Chebyshev points x_j = cos(j pi / n), j = 0..n, and the differentiation matrix
    (Trefethen, Spectral Methods in MATLAB, cheb.m)."""
    j = np.arange(n + 1)
    x = np.cos(np.pi * j / n)
    c = np.where((j == 0) | (j == n), 2.0, 1.0) * (-1.0) ** j
    dx = x[:, None] - x[None, :]
    d = np.outer(c, 1.0 / c) / (dx + np.eye(n + 1))
    d -= np.diag(d.sum(axis=1))
    return x, d


def generator_matrices(k, tau, omega0, mu, nodes: int):
    """B^{-1} A of the collocated infinitesimal generator, stacked over broadcast (k, tau).

    State x = (theta, theta'): d/dt [x + Dn x(t - tau)] = A0 x + A1 x(t - tau), with
    Dn = [[0, 0], [0, k]], A0 = [[0, 1], [-w0^2, -2 mu]], A1 = [[0, 0], [0, -2 mu k]].
    Unknowns phi_j at the Chebyshev nodes theta_j = tau (x_j - 1) / 2 in [-tau, 0]. Rows
    j = 1..n: (D phi)_j = lambda phi_j; row 0, the splicing condition:
    lambda (phi_0 + Dn phi_n) = A0 phi_0 + A1 phi_n. B = I + E with E the block Dn at (0, n),
    E^2 = 0, so B^{-1} = I - E. Returns an array of shape (..., 2(n+1), 2(n+1)).
    """
    k, tau = np.broadcast_arrays(np.asarray(k, float), np.asarray(tau, float))
    _, d = _chebyshev(nodes)
    size = 2 * (nodes + 1)
    shape = k.shape
    a = np.zeros(shape + (size, size))
    # Derivative rows for theta and theta' (interleaved: index 2 j + c).
    dtheta = (2.0 / tau)[..., None, None] * d  # d/dtheta on [-tau, 0]
    for comp in (0, 1):
        a[..., 2 + comp::2, comp::2] = dtheta[..., 1:, :]
    # Splicing row block 0: A0 phi_0 + A1 phi_n.
    a[..., 0, 1] = 1.0
    a[..., 1, 0] = -omega0 * omega0
    a[..., 1, 1] = -2.0 * mu
    a[..., 1, size - 1] = -2.0 * mu * k
    # B^{-1} A = A - E A: E A puts k * (row 2n+1 of A) into row 1.
    a[..., 1, :] -= k[..., None] * a[..., size - 1, :]
    return a


def _candidates(k, tau, omega0, mu, nodes):
    """Eigenvalues of the collocated generator with Im >= 0 that the nodes resolve."""
    eig = np.linalg.eigvals(generator_matrices(k, tau, omega0, mu, nodes))
    # Keep the part of the spectrum the collocation resolves: |lambda tau| below ~ nodes.
    tau_b = np.broadcast_to(np.asarray(tau, float), np.shape(eig)[:-1])[..., None]
    ok = np.isfinite(eig) & (eig.imag >= -1e-9) & (np.abs(eig) * tau_b < RESOLVED * nodes)
    return np.where(ok, eig, np.nan + 0j)


# ---------------------------------------------------------------------------------------
# Public API
# ---------------------------------------------------------------------------------------

def characteristic_roots(k: float, tau: float, omega0: float, mu: float,
                         nodes: int | None = None) -> np.ndarray:
    """Every characteristic root with Im s >= 0 that ``nodes`` Chebyshev nodes resolve
    (|s tau| < 0.8 nodes; default: twice ``nodes_for(tau)``, at least 32), polished by Newton,
    sorted by decreasing real part. ``nodes`` below ``nodes_for(tau)`` is refused: so few
    cannot resolve the pendulum branch and the neutral chain's first roots, and the rightmost
    root they give may be the wrong one."""
    _check_plant(omega0, mu)
    k = float(_check_gain(k))
    tau = float(_check_delay(tau, omega0))
    if nodes is None:
        nodes = max(32, 2 * nodes_for(tau, omega0))
    elif not (isinstance(nodes, (int, np.integer)) and nodes >= nodes_for(tau, omega0)):
        raise ValueError(f"nodes must be an integer >= {nodes_for(tau, omega0)} to resolve the "
                         f"roots at tau = {tau:.6g} s (|s tau| up to about 3 pi); got {nodes!r}")
    if k == 0.0:
        return np.sort_complex(np.roots([1.0, 2.0 * mu, omega0 * omega0]))[::-1][:1]
    cand = _candidates(k, tau, omega0, mu, nodes)
    cand = cand[np.isfinite(cand)]
    roots, ok = newton_polish(cand, k, tau, omega0, mu)
    roots = roots[ok]
    # Newton may move a rough eigenvalue onto a root that another one found: deduplicate.
    roots = roots[np.argsort(-roots.real)]
    unique = []
    for r in roots:
        r = complex(r.real, abs(r.imag)) if abs(r.imag) < 1e-9 * (1 + abs(r)) else r
        if r.imag < 0:
            continue
        if not any(abs(r - u) < 1e-8 * (1 + abs(u)) for u in unique):
            unique.append(r)
    return np.array(unique, dtype=complex)


def rightmost_root(k: float, tau: float, omega0: float, mu: float,
                   nodes: int | None = None) -> complex:
    """The characteristic root with the largest real part, over all roots (Im s >= 0 of a pair).

    Not only the branch continued from i w0: at larger k the first roots of the neutral chain
    near Re s = ln|k| / tau can be rightmost. Raises ``ValueError`` for |k| >= 1 (not
    strongly stable), tau <= 0, w0 <= 0 or mu < 0.
    """
    roots = characteristic_roots(k, tau, omega0, mu, nodes)
    if roots.size == 0:
        raise RuntimeError(f"no characteristic root resolved at k = {k}, tau = {tau}; "
                           f"raise nodes (now {nodes})")
    return complex(roots[0])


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


def nodes_for(tau_max: float, omega0: float) -> int:
    """Chebyshev nodes that resolve the pendulum branch (|s tau| ~ w0 tau, with margin) and
    the neutral chain's first two roots (|s tau| ~ pi, 3 pi) for delays up to ``tau_max``."""
    reach = max(1.5 * omega0 * tau_max, 3 * np.pi) + 2.0
    return int(np.ceil(reach / RESOLVED))


def damping_map_spectral(k_values, tau_values, omega0: float, mu: float,
                         chunk: int = 2000) -> DampingMap:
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
        cols = order[g:g + per_group]
        nodes = nodes_for(tau[cols].max(), omega0)
        kk, tt = np.meshgrid(k, tau[cols], indexing="ij")
        root[:, cols] = _rightmost_batch(kk.ravel(), tt.ravel(), omega0, mu,
                                         nodes).reshape(kk.shape)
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


def damping_map(k_values, tau_values, omega0: float, mu: float, tracked: int = 6,
                reseed: int = 40, chain: int = 3) -> DampingMap:
    """The rightmost root over a (k, tau) grid (``DampingMap``), by continuation in tau: for every gain at once, the ``tracked``
    rightmost roots at one delay are Newton's starting points at the next, together with the
    neutral chain's analytic starts s ~ (ln|k| + i (2m + 1) pi) / tau for k > 0 (2 m pi for
    k < 0), m < ``chain``, which catch a chain root before it becomes rightmost; every
    ``reseed``-th delay the spectral method (``damping_map_spectral``'s) starts the tracked
    set afresh.
    The same rightmost roots as ``damping_map_spectral`` (to 1e-10; tested on grids and at
    random points) in about a tenth of the time. The delays are taken in increasing order."""
    _check_plant(omega0, mu)
    k = _check_gain(np.atleast_1d(k_values)).ravel()
    tau = _check_delay(np.atleast_1d(tau_values), omega0).ravel()
    if not (int(reseed) >= 1 and int(tracked) >= 1 and int(chain) >= 0):
        raise ValueError(f"reseed and tracked must be >= 1 and chain >= 0; got {reseed!r}, "
                         f"{tracked!r}, {chain!r}")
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
            starts = np.take_along_axis(cand, order[:, :max(tracked, POLISHED)], axis=1)
        else:
            starts = np.concatenate([current, (log_k[:, None] + 1j * chain_phase) / t], axis=1)
        roots, ok = newton_polish(np.where(np.isfinite(starts), starts, 0.0), k[:, None], t,
                                  omega0, mu, iterations=60 if j % require_int == 0 else 12)
        current = _top_distinct(np.where(ok & np.isfinite(starts), roots, np.nan), tracked)
        best = current[:, 0]
        for i in np.nonzero(~np.isfinite(best))[0]:  # nothing converged: the full method
            best[i] = rightmost_root(k[i], t, omega0, mu)
        root[:, col] = best
    return DampingMap(k=k, tau=tau, root=root)


def _rightmost_batch(k, tau, omega0, mu, nodes):
    cand = _candidates(k, tau, omega0, mu, nodes)
    # Polish only the rightmost few: the collocation places the rightmost roots to a few
    # digits, so one of these converges to the rightmost root.
    order = np.argsort(-np.where(np.isfinite(cand), cand.real, -np.inf), axis=1)
    cand = np.take_along_axis(cand, order[:, :POLISHED], axis=1)
    roots, ok = newton_polish(np.where(np.isfinite(cand), cand, 0.0), k[:, None], tau[:, None],
                              omega0, mu)
    ok &= np.isfinite(cand)
    best = np.argmax(np.where(ok, roots.real, -np.inf), axis=1)
    out = roots[np.arange(roots.shape[0]), best]
    for i in np.nonzero(~np.any(ok, axis=1))[0]:
        out[i] = rightmost_root(k[i], tau[i], omega0, mu, nodes=2 * nodes)
    return np.where(out.imag < 0, out.conj(), out)


def best_delay(k: float, omega0: float, mu: float, tau_max: float | None = None,
               samples: int = 400) -> tuple[float, float]:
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
    found = minimize_scalar(lambda t: rightmost_root(k, t, omega0, mu).real, bounds=(lo, hi),
                            method="bounded", options={"xatol": 1e-10 * tau_max})
    return float(found.x), -float(found.fun)


@dataclass
class Branch:
    """One transition curve (sigma = 0): delays, gains and crossing frequencies."""

    tau: np.ndarray
    k: np.ndarray
    omega: np.ndarray


def stability_boundaries(omega0: float, mu: float, tau_max: float, k_max: float = 0.999,
                         points: int = 4000) -> list[Branch]:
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


def first_instability_delay(k: float, omega0: float, mu: float, tau_max: float,
                            samples: int = 2000) -> float:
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
    grid = np.unique(np.concatenate([
        [tiny], np.linspace(tau_max / samples, tau_max, samples),
        [c * (1 + e) for c in crossings for e in (-1e-6, 1e-6) if tiny < c * (1 + e) <= tau_max]]))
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
