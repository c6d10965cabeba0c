"""The experiment model's calibration machinery (the runs themselves: test_experiment.py,
test_batch_experiment.py and the reproduce entry)."""

import math
import subprocess
import sys
from dataclasses import replace

import numpy as np
import pytest

from cranedrake import params
from cranedrake.calibration import experiment as em
from cranedrake.lanes.experiment import run_experiment_lanes


def test_reproduces_means_both_numbers_within_the_tolerance():
    good = {"peak_rad": 0.11, "boom_pp_rad": 0.12, "boom_pp_steady_rad": 0.05}
    assert em.reproduces(good) and not em.reproduces(good, steady=True)
    assert not em.reproduces(dict(good, peak_rad=0.2))
    assert not em.reproduces(dict(good, peak_rad=math.nan))


def test_every_unknown_has_a_range_that_holds_its_nominal_value():
    for name, (lo, hi) in em.RANGES.items():
        assert lo < hi and lo <= getattr(em.NOMINAL, name) <= hi, name
    for a, b in em.PAIRS:
        assert a in em.RANGES and b in em.RANGES
    assert len(em.ALL_PAIRS) == 15
    sensors = em.Unknowns(tilt_lag=0.0, tilt_noise_deg=0.0).sensors()
    assert sensors.tilt_lag is None and sensors.tilt_noise is None
    assert em.NOMINAL.sensors().breakaway == pytest.approx(2.0 * 1.3)


def test_map_cases_walk_each_pair_s_grid_the_others_at_their_base():
    cases = em.map_cases((("friction", "tilt_lag"),), points=3)
    assert len(cases) == 9
    assert [c.friction for c in cases[:3]] == [0.5] * 3
    assert [c.tilt_lag for c in cases[:3]] == pytest.approx([0.0, 0.15, 0.3])
    assert {c.servo_pole for c in cases} == {em.NOMINAL.servo_pole}
    with pytest.raises(params.ParameterError, match="pair"):
        em.map_cases((("friction", "friction"),))


def test_outcomes_are_the_means_and_spreads_over_the_seeds():
    """A case's outcome is the mean and standard deviation over its seeds of the lanes' own
    numbers; a noise-free case has no spread; cases with another tilt rate run apart."""
    noisy = em.Case(em.CALIBRATED)
    quiet = em.Case(replace(em.CALIBRATED, tilt_noise_deg=0.0))
    fast = em.Case(em.CALIBRATED, em.CALIBRATED.sensors(tilt_sample_rate=100.0))
    got = em.outcomes([noisy, quiet, fast], horizon=2.0, seeds=3)
    lanes = run_experiment_lanes(noisy.lanes(3), params.scale_model_resonant_motion(), 2.0)
    peaks = lanes.stats[:, 0]
    assert len(set(peaks)) == 3  # three noise realisations
    assert got[0]["peak_rad"] == pytest.approx(np.mean(peaks), rel=1e-12)
    assert got[0]["peak_rad_sd"] == pytest.approx(np.std(peaks), rel=1e-12)
    assert got[1]["peak_rad_sd"] == 0.0 and got[1]["strikes"] == got[1]["unreachable"] == 0
    assert got[2]["peak_rad"] != got[0]["peak_rad"]
    with pytest.raises(params.ParameterError, match="seeds"):
        em.outcomes([noisy], seeds=0)


def test_one_case_on_the_diagram_is_the_lane_s():
    """``outcome`` (the experiment diagram itself) and the case's first seed on the
    interpreted lane give the same numbers (the lanes are the diagram bit for bit)."""
    case = em.Case(em.CALIBRATED)
    lane = run_experiment_lanes(
        case.lanes(1), params.scale_model_resonant_motion(), 2.0, compiled=False
    ).outcome(0)
    diagram = em.outcome(em.CALIBRATED, 2.0)
    for key, value in diagram.items():
        if value is None:
            assert lane[key] is None, key
        else:
            assert lane[key] == pytest.approx(value, abs=1e-15), key


def test_the_experiment_lanes_compile_in_a_process_that_imports_nothing_else():
    """A reproduce worker imports only what its entry needs: the compiled experiment kernel
    must find every physics function it calls registered (a planar function the experiment
    shares once was registered only by the planar lanes' module)."""
    code = (
        "from cranedrake import params\n"
        "from cranedrake.calibration import experiment as em\n"
        "from cranedrake.lanes.experiment import run_experiment_lanes\n"
        "batch = run_experiment_lanes(em.Case(em.CALIBRATED).lanes(1),\n"
        "                             params.scale_model_resonant_motion(), 1.0)\n"
        "print(batch.outcome(0)['peak_rad'])\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr[-2000:]
    assert float(done.stdout.split()[-1]) > 0


@pytest.mark.slow  # the default suite checks it through reproduce's experiment_model.*
def test_two_families_reproduce_fig_6_6_and_a_better_motor_tells_them_apart():
    """On the widened ranges (friction to 12 N m, the servo down to 1.5 w0) the soft servo
    with heavy friction (``FRICTION_FAMILY``, nominal sensors) reproduces both of Fig 6.6's
    numbers as the calibrated noisy sensor does; a quarter of the friction moves them apart:
    the friction family's peak falls (measured 0.124 -> 0.057 rad), the sensor family's rises
    (0.080 -> 0.117: its friction damps the noise-driven motion)."""
    assert em.RANGES["friction"][1] >= 12.0 and em.RANGES["servo_pole"][0] <= 1.5
    fam, cal = em.FRICTION_FAMILY, em.CALIBRATED
    cases = [
        em.Case(fam),
        em.Case(replace(fam, friction=fam.friction / 4)),
        em.Case(cal),
        em.Case(replace(cal, friction=cal.friction / 4)),
    ]
    family, family_motor, sensor, sensor_motor = em.outcomes(cases, seeds=4)
    assert em.reproduces(family) and em.reproduces(sensor)
    assert family_motor["peak_rad"] < 0.7 * family["peak_rad"]
    assert sensor_motor["peak_rad"] > 1.2 * sensor["peak_rad"]
