"""cranedrake.stability against closed forms, a second root finder and the thesis's structure."""

import numpy as np
import pytest

from cranedrake import params, stability

CARGO = params.scale_model().cargo
W0, MU, T = CARGO.natural_frequency, CARGO.damping, CARGO.period


def _grid_newton_roots(k, tau, omega0, mu):
    """An independent root finder: Newton from a dense grid of starting points."""
    re = np.linspace(-8 / tau, 3.0, 40)
    im = np.linspace(0, 50 / tau, 300)
    roots, ok = stability.newton_polish(
        (re[:, None] + 1j * im[None, :]).ravel(), k, tau, omega0, mu
    )
    return roots[ok & (roots.imag > -1e-9)]


def test_boundaries_match_closed_form_for_mu_zero():
    """mu = 0: tau_n = n pi sqrt(1 + (-1)^n k) / w0."""
    branches = stability.stability_boundaries(W0, 0.0, 3 * T)
    assert len(branches) > 10
    n = np.arange(1, 400)[:, None]
    for br in branches:
        closed = n * np.pi * np.sqrt(1 + (-1.0) ** n * br.k[None, :]) / W0
        assert np.min(np.abs(closed - br.tau[None, :]), axis=0).max() < 1e-9 * T
    # The first one: tau_1 = pi sqrt(1 - k) / w0, reached as k -> 0 at T / 2.
    first = stability.first_instability_delay(0.05, W0, 0.0, 2 * T)
    assert first == pytest.approx(np.pi * np.sqrt(1 - 0.05) / W0, rel=1e-9)


def test_boundaries_solve_eqs_5_10_and_5_11_with_damping():
    for br in stability.stability_boundaries(W0, MU, 2 * T):
        w, k, tau = br.omega, br.k, br.tau
        eq510 = W0**2 - w**2 * (1 + k * np.cos(w * tau)) + 2 * k * MU * w * np.sin(w * tau)
        eq511 = 2 * MU + 2 * k * MU * np.cos(w * tau) + k * w * np.sin(w * tau)
        assert np.max(np.abs(eq510)) < 1e-9 * W0**2
        assert np.max(np.abs(eq511)) < 1e-9 * W0


@pytest.mark.parametrize("tau_over_T", [0.1, 0.25, 0.4, 0.6, 0.8])
def test_small_gain_damping_is_first_order_in_k(tau_over_T):
    """mu = 0, small k: damping = (k w0 / 2) sin(w0 tau) + O(k^2)."""
    tau = tau_over_T * T
    errors = []
    for k in (1e-3, 2e-3):
        damping = -stability.rightmost_root(k, tau, W0, 0.0).real
        errors.append(abs(damping - k * W0 / 2 * np.sin(W0 * tau)))
    # The remainder is second order: it grows four-fold when k doubles.
    assert errors[0] < 1e-2 * 1e-3 * W0
    assert errors[1] / errors[0] == pytest.approx(4.0, rel=0.05)


@pytest.mark.parametrize(
    "k, tau_over_T", [(0.05, 0.25), (0.5, 0.27), (0.9, 0.3), (-0.6, 0.7), (0.3, 1.4), (0.8, 0.05)]
)
def test_roots_satisfy_the_characteristic_equation_and_the_rightmost_is_found(k, tau_over_T):
    tau = tau_over_T * T
    roots = stability.characteristic_roots(k, tau, W0, MU)
    assert roots.size >= 2
    assert np.all(stability.characteristic_residual(roots, k, tau, W0, MU) < 1e-10)
    assert np.all(np.diff(roots.real) <= 0)
    grid = _grid_newton_roots(k, tau, W0, MU)
    assert stability.rightmost_root(k, tau, W0, MU).real == pytest.approx(
        grid.real.max(), abs=1e-10
    )


def test_rightmost_root_can_leave_the_primary_branch():
    """The thesis's scale-model gains, k = 0.5 and tau = 0.55 s: the root continued from
    +i w0 (the pendulum branch) is not the rightmost; the first root of the neutral chain,
    near Im s = pi / tau, is."""
    k, tau = 0.5, 0.55
    primary = 1j * W0
    for kk in np.linspace(0, k, 101)[1:]:  # continue the branch from +i w0 at k = 0
        primary, ok = stability.newton_polish(primary, kk, tau, W0, MU)
        assert ok
    right = stability.rightmost_root(k, tau, W0, MU)
    assert right.real > primary.real + 0.1
    assert abs(right.imag - np.pi / tau) < 0.05 * np.pi / tau
    assert abs(primary.imag - W0) < 0.25 * W0
    assert right.real > np.log(k) / tau  # the chain lies to the right of ln|k| / tau


def test_damping_map_matches_pointwise_roots_and_the_thesis_structure():
    k = np.array([0.02, 0.05, 0.3, 0.5, 0.8])
    tau = np.array([0.1, 0.25, 0.4, 0.5, 0.6, 0.75, 0.9]) * T
    dmap = stability.damping_map(k, tau, W0, MU)
    for i, kk in enumerate(k):
        for j, tt in enumerate(tau):
            assert dmap.root[i, j] == pytest.approx(
                stability.rightmost_root(kk, tt, W0, MU), abs=1e-9
            )
    assert dmap.damping.shape == (5, 7)
    # Small k: stable lobe around T/4, unstable beyond T/2.
    assert dmap.damping[1, 1] > 0 and dmap.damping[1, 5] < 0
    # The damping ratio is -Re/|s|.
    assert dmap.damping_ratio[1, 1] == pytest.approx(-dmap.root[1, 1].real / abs(dmap.root[1, 1]))


def test_best_delay_maximizes_damping():
    tau_best, damping = stability.best_delay(0.5, W0, MU)
    assert 0.2 * T < tau_best < 0.35 * T
    for d in (-0.01 * T, 0.01 * T):
        assert -stability.rightmost_root(0.5, tau_best + d, W0, MU).real <= damping + 1e-12
    grid = stability.damping_map([0.5], np.linspace(0.01, 1, 300) * T, W0, MU).damping
    assert damping >= grid.max() - 1e-9


def test_bad_input_is_refused_with_named_parameters():
    with pytest.raises(ValueError, match="cable length l must be > 0"):
        stability.omega0_from_length(0.0, 9.81)
    with pytest.raises(ValueError, match="cable length l"):
        stability.omega0_from_length(-1.0, 9.81)
    with pytest.raises(ValueError, match="mu must be"):
        stability.rightmost_root(0.1, 1.0, W0, -0.01)
    with pytest.raises(ValueError, match="omega0"):
        stability.rightmost_root(0.1, 1.0, 0.0, 0.0)
    with pytest.raises(ValueError, match="k must hold at least one"):
        stability.damping_map([], [1.0], W0, MU)
    with pytest.raises(ValueError, match="tau must hold at least one"):
        stability.damping_map([0.1], [], W0, MU)
    with pytest.raises(ValueError, match="not strongly stable"):
        stability.rightmost_root(1.0, 1.0, W0, MU)
    with pytest.raises(ValueError, match="not strongly stable"):
        stability.damping_map([0.5, -1.2], [1.0], W0, MU)
    with pytest.raises(ValueError, match="delay tau must be finite and > 0"):
        stability.rightmost_root(0.5, 0.0, W0, MU)


@pytest.mark.parametrize("preset", [params.scale_model, params.tacs1])
def test_continuation_map_equals_the_spectral_map(preset):
    """``damping_map`` (continuation in tau) gives the spectral method's rightmost root at
    every point of a grid (both signs of k, delays to two periods), and at random points."""
    cargo = preset().cargo
    w0, mu, T = cargo.natural_frequency, cargo.damping, cargo.period
    k = np.linspace(-0.95, 0.95, 41)
    tau = np.linspace(0.01, 2.0, 90) * T
    fast = stability.damping_map(k, tau, w0, mu)
    full = stability.damping_map_spectral(k, tau, w0, mu)
    assert np.max(np.abs(fast.root - full.root) / np.abs(full.root)) < 1e-10
    rng = np.random.default_rng(5)
    k_random, tau_random = rng.uniform(-0.9, 0.9, 5), rng.uniform(0.02, 1.5, 30) * T
    fast = stability.damping_map(k_random, tau_random, w0, mu)  # unsorted delays
    for i, kk in enumerate(k_random):
        for j in range(0, tau_random.size, 6):
            assert fast.root[i, j] == pytest.approx(
                stability.rightmost_root(kk, tau_random[j], w0, mu), rel=1e-10
            )
