"""Extreme statistics over an exposure (``cranedrake.extremes``) against Monte Carlo samples of
the laws they assume, and the refusals of their inputs."""

import math

import numpy as np
import pytest

from cranedrake import extremes
from cranedrake.params import ParameterError


def test_rayleigh_level_is_the_quantile_of_the_largest_of_n_rayleigh_maxima():
    """20000 draws of the largest of N = 1080 Rayleigh peaks (3 h of a 10 s response): the
    empirical 0.9 quantile within 1 % of the closed form."""
    rng = np.random.default_rng(1)
    sigma, period, exposure = 0.05, 10.0, 10800.0
    n = int(exposure / period)
    peaks = sigma * np.sqrt(-2 * np.log(rng.random((20000, n))))
    largest = peaks.max(axis=1)
    level = extremes.rayleigh_level(sigma, exposure, period, 0.9)
    assert np.quantile(largest, 0.9) == pytest.approx(level, rel=0.01)
    assert np.mean(largest <= level) == pytest.approx(0.9, abs=0.01)


def test_the_most_probable_maximum_is_the_level_at_its_own_probability():
    """The mode of the largest, sigma sqrt(2 ln N), is not exceeded with (1 - 1/N)^N ~ 1/e."""
    sigma, period, exposure = 1.0, 8.0, 10800.0
    n = exposure / period
    p = (1 - 1 / n) ** n
    assert extremes.rayleigh_level(sigma, exposure, period, p) == pytest.approx(
        extremes.most_probable_maximum(sigma, exposure, period), rel=1e-9
    )
    assert p == pytest.approx(math.exp(-1), rel=1e-3)


def test_gumbel_level_carries_window_maxima_to_the_exposure():
    """Window maxima of Gumbel(a, b): the fit recovers them, and the level over 18 windows
    equals the 0.9 quantile of the largest of 18 draws (Monte Carlo), within its standard
    error."""
    rng = np.random.default_rng(2)
    a, b = 2.0, 0.3
    draws = a - b * np.log(-np.log(rng.random(4000)))
    fa, fb = extremes.gumbel_fit(draws)
    assert fa == pytest.approx(a, abs=0.03) and fb == pytest.approx(b, rel=0.05)
    level, se = extremes.gumbel_level(draws, 600.0, 10800.0, 0.9)
    largest = (a - b * np.log(-np.log(rng.random((20000, 18))))).max(axis=1)
    assert abs(level - np.quantile(largest, 0.9)) < 3 * se + 0.01
    assert 0 < se < 0.05


def test_zero_crossing_period_from_moments():
    assert extremes.zero_crossing_period(4.0, 1.0) == pytest.approx(4 * math.pi)


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda: extremes.rayleigh_level(1.0, 10800.0, 10.0, 1.0), "probability"),
        (lambda: extremes.rayleigh_level(1.0, -1.0, 10.0, 0.9), "exposure"),
        (lambda: extremes.rayleigh_level(1.0, 10800.0, 0.0, 0.9), "period"),
        (lambda: extremes.gumbel_fit([1.0]), "maxima"),
        (lambda: extremes.gumbel_level([1.0, 2.0], 600.0, 60.0, 0.9), "exposure"),
    ],
)
def test_bad_inputs_are_refused_by_name(call, match):
    with pytest.raises(ParameterError, match=match):
        call()


def test_the_gumbel_fit_is_the_method_of_moments_with_the_sample_variance():
    """Maxima 1, 2, 3: mean 2, sample standard deviation (n - 1) 1, so the scale is
    sqrt(6) / pi and the location 2 - 0.5772 sqrt(6) / pi (the moments of a Gumbel law)."""
    a, b = extremes.gumbel_fit([1.0, 2.0, 3.0])
    assert b == pytest.approx(math.sqrt(6.0) / math.pi, rel=1e-12)
    assert a == pytest.approx(2.0 - 0.5772156649 * math.sqrt(6.0) / math.pi, rel=1e-9)


def test_the_gumbel_level_s_standard_error_is_its_spread_over_samples():
    """Kite's standard error of the moments estimator, against the spread of the estimate
    over 4000 samples of 400 window maxima drawn from a known Gumbel law (a = 1, b = 0.3), at
    the 3 h extreme of 10 min windows with p = 0.9 (the study's defaults): within 4 % (the
    Monte Carlo's own 1 / sqrt(2 x 4000) is 1.1 %; the formula is asymptotic: 5 % high at 40
    maxima, measured). A 1.1396 read as 2.1396 is 9 % off, a 1.1 as 2.1 29 %."""
    rng = np.random.default_rng(11)
    a, b, n = 1.0, 0.3, 400
    window, exposure, p = 600.0, 10800.0, 0.9
    y = math.log(exposure / window) - math.log(-math.log(p))
    estimates, errors = [], []
    for _ in range(4000):
        sample = a - b * np.log(-np.log(rng.uniform(size=n)))
        level, se = extremes.gumbel_level(sample, window, exposure, p)
        estimates.append(level)
        errors.append(se)
    assert np.mean(estimates) == pytest.approx(a + b * y, rel=0.01)  # unbiased to 1 %
    assert np.mean(errors) == pytest.approx(np.std(estimates), rel=0.04)
