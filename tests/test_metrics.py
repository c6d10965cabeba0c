"""Metrics on synthetic signals with known answers."""

import numpy as np
import pytest

from cranedrake import metrics


def test_peak_reduction_and_peak_to_peak():
    t = np.linspace(0, 10, 1001)
    x = 0.5 * np.sin(2 * np.pi * t) + 0.1
    assert metrics.peak(x) == pytest.approx(0.6, rel=1e-6)
    assert metrics.peak_to_peak(t, x) == pytest.approx(1.0, rel=1e-6)
    assert metrics.reduction_pct(2.0, 0.5) == 75.0
    with pytest.raises(ValueError):
        metrics.reduction_pct(0.0, 1.0)


def test_settling_of_a_decay_onto_a_steady_oscillation():
    """x = (A0 e^{-s t} + a) sin(w t): the envelope reaches 2a when A0 e^{-s t} = a."""
    T, s, A0, a = 2.0, 0.2, 1.0, 0.01
    t = np.arange(0, 120, 0.002)
    x = (A0 * np.exp(-s * t) + a) * np.sin(2 * np.pi * t / T)
    res = metrics.settling(t, x, T)
    t_expected = np.log(A0 / a) / s
    # The forward envelope over [t, t + T) reaches the threshold about one period before the
    # instantaneous amplitude does.
    assert res["settle_time_s"] == pytest.approx(t_expected - T, abs=T)
    assert res["final_amplitude"] == pytest.approx(a, rel=1e-2)


def test_settling_floor_for_a_decay_to_nothing():
    T, s = 1.0, 1.0
    t = np.arange(0, 60, 0.001)
    x = np.exp(-s * t) * np.cos(2 * np.pi * t)
    res = metrics.settling(t, x, T, floor_fraction=0.01)
    assert res["settle_time_s"] == pytest.approx(np.log(100) / s - T, abs=T)


def test_log_decrement_of_a_damped_sinusoid():
    zeta, wn = 0.05, 3.0
    wd = wn * np.sqrt(1 - zeta**2)
    t = np.arange(0, 20, 0.001)
    x = np.exp(-zeta * wn * t) * np.cos(wd * t)
    res = metrics.log_decrement(t, x)
    assert res["zeta"] == pytest.approx(zeta, rel=1e-4)
    assert res["sigma"] == pytest.approx(zeta * wn, rel=1e-4)
    assert res["period"] == pytest.approx(2 * np.pi / wd, rel=1e-5)


def test_bad_series_are_refused():
    with pytest.raises(ValueError, match="increasing"):
        metrics.envelope([0, 0, 1], [1, 2, 3], 1.0)
    with pytest.raises(ValueError, match="shorter than one period"):
        metrics.envelope([0, 1, 2], [1, 2, 3], 10.0)
    with pytest.raises(ValueError, match="span"):
        metrics.settling(np.arange(10.0), np.ones(10), 5.0)
