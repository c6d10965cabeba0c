"""The one run-record type: signals on a time base with units, CSV and NPZ, summary."""

import numpy as np
import pytest

from cranedrake import params
from cranedrake.builders import BoomDrive, build_crane_diagram, build_platform_diagram
from cranedrake.files.record import Channel, RunRecord


def _record():
    t = np.linspace(0.0, 1.0, 11)
    return RunRecord(
        t=t,
        signals={
            "theta": np.sin(t),
            "beta": 0.5 + 0.1 * t,
            "beta_dot": np.full_like(t, 0.1),
            "legs": np.vstack([t, 2 * t, 3 * t]),
        },
        units={"theta": "rad", "beta": "rad", "beta_dot": "rad/s", "legs": "rad"},
        horizon=1.0,
        steps=7,
    )


def test_signals_by_attribute_and_name_and_columns_with_units():
    run = _record()
    np.testing.assert_array_equal(run.theta, run["theta"])
    assert "legs" in run and "t" in run and "nope" not in run
    with pytest.raises(AttributeError, match="no signal or attribute 'nope'"):
        _ = run.nope
    cols = run.columns()
    assert list(cols) == ["t", "theta", "beta", "beta_dot", "legs_1", "legs_2", "legs_3"]
    assert run.column_units()["legs_3"] == "rad"


def test_csv_and_npz_round_trip(tmp_path):
    run = _record()
    run.to_csv(tmp_path / "r.csv")
    header, *rows = (tmp_path / "r.csv").read_text().splitlines()
    assert (
        header
        == "t [s],theta [rad],beta [rad],beta_dot [rad/s],legs_1 [rad],legs_2 [rad],legs_3 [rad]"
    )
    data = np.loadtxt(tmp_path / "r.csv", delimiter=",", skiprows=1)
    np.testing.assert_array_equal(data[:, 1], run.theta)  # repr of floats: exact
    np.testing.assert_array_equal(data[:, 6], run.legs[2])
    run.to_npz(tmp_path / "r.npz")
    with np.load(tmp_path / "r.npz") as z:
        np.testing.assert_array_equal(z["legs"], run.legs)
        np.testing.assert_array_equal(z["t"], run.t)


def test_a_csv_at_its_output_period_keeps_the_samples_at_its_multiples(tmp_path):
    """Every 0.1 s of a 0.01 s record: the samples at 0, 0.1, 0.2 ... (the first at or after
    each multiple), their values exact; a period at most the record's keeps every sample."""
    t = np.round(np.arange(0.0, 2.0 + 1e-9, 0.01), 12)
    run = RunRecord(t=t, signals={"theta": np.sin(t)}, units={"theta": "rad"}, horizon=2.0)
    run.to_csv(tmp_path / "r.csv", 0.1)
    data = np.loadtxt(tmp_path / "r.csv", delimiter=",", skiprows=1)
    np.testing.assert_allclose(data[:, 0], np.arange(21) * 0.1, atol=1e-12)
    np.testing.assert_array_equal(data[:, 1], np.sin(t[::10]))
    assert run.rows_every(0.01).size == run.rows_every(0.001).size == t.size
    with pytest.raises(ValueError, match="csv period"):
        run.rows_every(0.0)


def test_summary_statistics():
    run = _record()
    s = run.summary()
    assert s["peak_cable_angle_rad"] == pytest.approx(np.sin(1.0))
    assert s["rms_cable_angle_rad"] == pytest.approx(np.sqrt(np.mean(np.sin(run.t) ** 2)))
    assert s["boom_travel_rad"] == pytest.approx(0.1)
    assert s["boom_peak_rate_rad_s"] == pytest.approx(0.1)
    assert "strike_time_s" not in s


def test_inconsistent_records_are_refused():
    t = np.linspace(0, 1, 5)
    with pytest.raises(ValueError, match="samples"):
        RunRecord(t=t, signals={"x": np.zeros(4)}, units={"x": "m"}, horizon=1.0)
    with pytest.raises(ValueError, match="no unit"):
        RunRecord(t=t, signals={"x": np.zeros(5)}, units={}, horizon=1.0)
    with pytest.raises(ValueError, match="one unit per name"):
        Channel(("a", "b"), ("m",))


def test_crane_and_platform_runs_share_the_record_type():
    crane = params.scale_model()
    run = build_crane_diagram(
        crane, params.scale_model_resonant_motion(), params.SCALE_CONTROL, BoomDrive.PID
    ).simulate(1.0)
    assert isinstance(run, RunRecord)
    assert run.units["theta_ddot"] == "rad/s^2" and run.units["torque"] == "N m"
    assert {"roll_rate", "heave_acceleration", "tip_ay", "sway"} <= set(run.signals)
    platform = build_platform_diagram(params.ShipMotion()).simulate(0.1)
    assert isinstance(platform, RunRecord) and platform.actual_legs.shape[0] == 3
