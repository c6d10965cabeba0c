"""The experiment model's calibration machinery (the runs themselves: test_experiment.py and
the reproduce entry)."""

import math

import pytest

from cranedrake import experiment_model as em
from cranedrake.kinematics import UnreachableTipTarget


def test_reproduces_means_both_numbers_within_the_tolerance():
    good = {"peak_rad": 0.11, "boom_pp_rad": 0.12, "boom_pp_steady_rad": 0.05}
    assert em.reproduces(good) and not em.reproduces(good, steady=True)
    assert not em.reproduces(dict(good, peak_rad=0.2))
    assert not em.reproduces(dict(good, peak_rad=math.nan))


def test_a_case_beyond_reach_is_an_outcome_not_a_crash(monkeypatch):
    def unreachable(*args, **kwargs):
        raise UnreachableTipTarget("beyond reach")

    monkeypatch.setattr(em, "outcome", unreachable)
    unknowns, result = em._case((em.NOMINAL, 1.0))
    assert unknowns == em.NOMINAL.__dict__ and result["unreachable"]
    assert math.isnan(result["peak_rad"])


def test_every_unknown_has_a_range_that_holds_its_nominal_value():
    for name, (lo, hi) in em.RANGES.items():
        assert lo < hi and lo <= getattr(em.NOMINAL, name) <= hi, name
    for a, b in em.PAIRS:
        assert a in em.RANGES and b in em.RANGES
    sensors = em.Unknowns(tilt_lag=0.0, tilt_noise_deg=0.0).sensors()
    assert sensors.tilt_lag is None and sensors.tilt_noise is None
    assert em.NOMINAL.sensors().breakaway == pytest.approx(2.0 * 1.3)
