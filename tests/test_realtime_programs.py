"""The real-time programs (issue 29): ``cranedrake hil`` and ``replay`` end to end, the
controller and the simulated crane as two programs in two threads over one memq:// bus, the
refusal to start on a crane whose cable already swings, and the ``realtime`` section's bad
keys by name."""

import json
import re
import threading
from pathlib import Path

import numpy as np
import pytest
import yaml
from conftest import with_changes

from cranedrake.cli import main
from cranedrake.files.scenario import ScenarioError, parse_scenario
from cranedrake.realtime.programs import RefusedStart, run_controller, run_plant_sim

EXAMPLE = Path(__file__).resolve().parents[1] / "scenarios" / "tacs_realtime_hil.yaml"
BASE = yaml.safe_load(EXAMPLE.read_text())


def test_hil_writes_its_log_record_and_figures_and_the_log_replays(tmp_path, capsys):
    """``cranedrake hil`` at half real-time for 3 s with the sensors silent from 1 to 1.2 s:
    the log, its replayed CSV and plot, and a summary with the watchdog's time to the hold
    (within N sensor periods and the loop's latency); ``cranedrake replay`` reads the log."""
    args = ["hil", str(EXAMPLE), "--duration", "3", "--realtime-rate", "0.5"]
    assert main([*args, "--silent", "1:1.2", "--out", str(tmp_path)]) == 0
    name = BASE["name"]
    summary = json.loads((tmp_path / f"{name}_hil_summary.json").read_text())
    (after,) = summary["watchdog_hold_after_s"]
    assert 0.02 < after <= 0.02 + 0.04
    assert 0 < summary["latency_ms_median"] <= 15.0
    for suffix in ("_hil_log.npz", "_hil.csv", "_hil.png"):
        assert (tmp_path / f"{name}{suffix}").stat().st_size > 0
    header = (tmp_path / f"{name}_hil.csv").read_text().splitlines()[0]
    assert header.startswith("t [s],theta [rad]") and "hold [1]" in header
    out = tmp_path / "replayed"
    assert main(["replay", str(tmp_path / f"{name}_hil_log.npz"), "--out", str(out)]) == 0
    assert (out / f"{name}_hil_log.csv").read_text() == (tmp_path / f"{name}_hil.csv").read_text()
    assert "sensor messages over" in capsys.readouterr().out


def _two_programs(scenario, duration, rate=0.5):
    """The controller and the simulated crane, each its own program, in two threads on the
    scenario's memq:// bus; returns (controller run or its error, the crane's record)."""
    out, errors = {}, {}

    def controller():
        try:
            out["controller"] = run_controller(scenario, duration, rate)
        except RefusedStart as exc:
            errors["controller"] = exc

    def crane():
        out["crane"] = run_plant_sim(scenario, duration, rate)

    threads = [threading.Thread(target=f) for f in (controller, crane)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    return out.get("controller", errors.get("controller")), out["crane"]


def test_the_controller_and_the_crane_as_two_programs_on_one_bus():
    """Started apart, as on a crane: the controller waits for the sensors, checks them, takes
    the boom from the drive's brake without a kick (the luff torque continuous: each 5 ms
    within 1 % of the holding torque over the hand-over, its feed-forward seated on the
    torque the drive reports) and drives the boom on the law."""
    scenario = parse_scenario(with_changes(BASE, initial_cable_angle_deg=5.0, horizon_s=8))
    run, rec = _two_programs(scenario, 8.0, rate=1.0)
    modes = run.modes()
    assert modes[0] == "waiting" and modes[-1] == "auto" and "hold" not in modes
    first = rec["luff_torque"][0]
    change = np.max(np.abs(np.diff(rec["luff_torque"][rec.t < 1.0])))
    assert change < 0.01 * first
    assert np.ptp(rec.beta[rec.t > 2.0]) > 0.01  # on the law, blended in over a period
    assert np.max(np.abs(rec.theta)) < 1.5 * np.radians(5.0)


def test_a_crane_whose_cable_already_swings_hard_is_refused():
    """The crane starts with its cable at 25 deg (beyond the sensors' 20 deg range): the
    controller refuses to start, naming the sensor, its value and its range; the drive keeps
    the boom on its brake."""
    scenario = parse_scenario(with_changes(BASE, initial_cable_angle_deg=25.0))
    error, rec = _two_programs(scenario, 1.0)
    assert isinstance(error, RefusedStart)
    # the first message it reads: the cable at 25 deg, give or take a step of its swing
    pattern = r"the controller refused to start: sensor theta = 0\.436\d* rad is outside its "
    assert re.match(pattern + r"range \[-0\.349066, 0\.349066\] rad$", str(error))
    assert np.ptp(rec.beta) < 1e-3


@pytest.mark.parametrize(
    "changes, message",
    [
        ({"realtime.lcm_url": "udp://10.0.0.1"}, r"^realtime.lcm_url = 'udp://10.0.0.1': lcm_url"),
        ({"realtime.sensor_period_s": 0}, r"^realtime.sensor_period_s = 0.0: must be in"),
        ({"realtime.watchdog_periods": 0}, r"^realtime.watchdog_periods = 0: watchdog_periods"),
        ({"realtime.luff_max_deg": 2}, r"^realtime.luff_min_deg = 5.0: luff range must be"),
        ({"realtime.luff_rate_rad_s": -1}, r"^realtime.luff_rate_rad_s = -1.0: luff_rate must"),
        (
            {"controller": KeyError, "boom": "fixed"},
            r"^realtime: the real-time controller runs a law",
        ),
        ({"platform": True}, r"^realtime: the message sets are the planar and the 3-D"),
    ],
)
def test_bad_realtime_sections_are_refused_by_their_key(changes, message):
    with pytest.raises(ScenarioError, match=message):
        parse_scenario(with_changes(BASE, **changes))


def test_the_programs_name_a_missing_section_and_a_bad_silence(tmp_path, capsys):
    plain = tmp_path / "plain.yaml"
    plain.write_text(yaml.safe_dump(with_changes(BASE, realtime=KeyError)))
    assert main(["controller", str(plain), "--out", str(tmp_path)]) == 2
    assert "no realtime section" in capsys.readouterr().err
    assert main(["plant-sim", str(EXAMPLE), "--silent", "3:2", "--out", str(tmp_path)]) == 2
    assert "--silent must be START:END" in capsys.readouterr().err
