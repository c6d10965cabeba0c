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

import numpy as np

__all__ = [
    "RESOLVED",
    "POLISHED",
    "MAX_DELAY_PERIODS",
    "omega0_from_length",
    "characteristic_and_derivative",
    "characteristic",
    "characteristic_derivative",
    "characteristic_residual",
    "newton_polish",
    "generator_matrices",
    "nodes_for",
    "characteristic_roots",
    "rightmost_root",
]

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


def _as_numbers(values, name: str) -> np.ndarray:
    """``values`` as a float array, or a ``ValueError`` naming ``name`` (not numpy's
    ``TypeError``)."""
    try:
        return np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(
            f"{name} must be a number or a list of numbers; got {values!r:.60}"
        ) from None


def _check_gain(k):
    k = _as_numbers(k, "gain k")
    if k.size == 0:
        raise ValueError("k must hold at least one gain")
    if not np.all(np.isfinite(k)) or np.any(np.abs(k) >= 1):
        bad = k[~(np.abs(k) < 1)]
        raise ValueError(
            f"gain k must be in (-1, 1); got {bad.ravel()[:3].tolist()}: for |k| >= 1 the "
            "neutral loop is not strongly stable (its root chain reaches Re s = ln|k| / tau >= 0)"
        )
    return k


def _check_delay(tau, omega0=None):
    tau = _as_numbers(tau, "delay tau")
    if tau.size == 0:
        raise ValueError("tau must hold at least one delay")
    if not np.all(np.isfinite(tau)) or np.any(tau <= 0):
        bad = tau[~(np.isfinite(tau) & (tau > 0))]
        raise ValueError(f"delay tau must be finite and > 0 s; got {bad.ravel()[:3].tolist()}")
    if omega0 is not None:
        limit = MAX_DELAY_PERIODS * 2 * np.pi / omega0
        if np.any(tau > limit):
            raise ValueError(
                f"delay tau must be at most {MAX_DELAY_PERIODS:g} pendulum periods ({limit:.6g} s "
                f"here); got {tau[tau > limit].ravel()[:3].tolist()} s. The spectral method's "
                "matrices grow with tau / T; raise stability.MAX_DELAY_PERIODS to go further"
            )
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
        a[..., 2 + comp :: 2, comp::2] = dtheta[..., 1:, :]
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


def nodes_for(tau_max: float, omega0: float) -> int:
    """Chebyshev nodes that resolve the pendulum branch (|s tau| ~ w0 tau, with margin) and
    the neutral chain's first two roots (|s tau| ~ pi, 3 pi) for delays up to ``tau_max``."""
    reach = max(1.5 * omega0 * tau_max, 3 * np.pi) + 2.0
    return int(np.ceil(reach / RESOLVED))


def characteristic_roots(
    k: float, tau: float, omega0: float, mu: float, nodes: int | None = None
) -> np.ndarray:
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
        raise ValueError(
            f"nodes must be an integer >= {nodes_for(tau, omega0)} to resolve the "
            f"roots at tau = {tau:.6g} s (|s tau| up to about 3 pi); got {nodes!r}"
        )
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


def rightmost_root(
    k: float, tau: float, omega0: float, mu: float, nodes: int | None = None
) -> complex:
    """The characteristic root with the largest real part, over all roots (Im s >= 0 of a pair).

    Not only the branch continued from i w0: at larger k the first roots of the neutral chain
    near Re s = ln|k| / tau can be rightmost. Raises ``ValueError`` for |k| >= 1 (not
    strongly stable), tau <= 0, w0 <= 0 or mu < 0.
    """
    roots = characteristic_roots(k, tau, omega0, mu, nodes)
    if roots.size == 0:
        raise RuntimeError(
            f"no characteristic root resolved at k = {k}, tau = {tau}; raise nodes (now {nodes})"
        )
    return complex(roots[0])
