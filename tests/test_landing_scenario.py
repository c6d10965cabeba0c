"""A scenario's ``landing`` section (``files.scenario_landing``): the scene the crane puts the
tip in (the lighter alongside, the landing point under the tip), ``cranedrake simulate``
writing a landing's files, and every bad input refused by its key."""

import json
import math

import pytest
import yaml
from conftest import chromium, open_in_chromium, with_changes

from cranedrake import cli, params
from cranedrake.files.scenario import ScenarioError, parse_scenario
from cranedrake.files.scenario_landing import TACS_BEAM

BASE = {
    "name": "landing",
    "crane": {"preset": "tacs1", "damping_per_s": 0.001, "luff_angle_deg": 50},
    "sea": {"hs_m": 1.0, "tp_s": 7.5, "heading_deg": 90, "seed": 1, "components": 80},
    "ship": {"rao": "tacs1_proxy"},
    "slew_deg": 90,
    "horizon_s": 40,
    "landing": {"lighter": {"rao": "tacs1_proxy"}, "start_height_m": 6,
                "routine": {"mode": "naive"}},
}  # fmt: skip


def _with(**changes):
    return with_changes(BASE, **changes)


def test_the_lighter_lies_alongside_under_the_boom_tip():
    """The tip at the crane's station, the boom's outreach and height at its luff angle
    (params.Boom); the lighter's side 2 m from the crane ship's (Table 6.1's 76 ft beam); the
    landing point the spot of its deck under the tip, its deck 1.88 m above its centre."""
    s = parse_scenario(BASE).landing.scene
    boom = params.tacs1(luff_angle=math.radians(50)).boom
    assert s.tip[0] == pytest.approx(params.TACS_CRANE2_POSITION[0])
    assert s.tip[1] == pytest.approx(boom.nominal_tip_x)
    assert s.tip[2] == pytest.approx(-boom.nominal_tip_height)
    assert s.lighter[1] == pytest.approx(TACS_BEAM / 2 + 2.0 + 21.95 / 2)
    assert s.lighter[1] + s.landing_point[1] == pytest.approx(s.tip[1])
    assert s.landing_point[2] == pytest.approx(-1.88)
    port = parse_scenario(_with(slew_deg=270)).landing.scene
    assert port.lighter[1] == pytest.approx(-s.lighter[1])  # alongside to port


def test_simulate_writes_a_landing_s_files(tmp_path):
    """``cranedrake simulate`` on a landing: the CSV (the landing's columns), the NPZ, the
    plot, the Meshcat animation (both ships, the boom, the rope, the container; opened in
    headless Chromium where it is installed) and the summary with the landing's criteria;
    the cargo lands."""
    path = tmp_path / "landing.yaml"
    path.write_text(yaml.safe_dump(_with(**{"outputs.animation": True})))
    assert cli.main(["simulate", str(path), "--out", str(tmp_path / "out")]) == 0
    out = tmp_path / "out"
    summary = json.loads((out / "landing_summary.json").read_text())
    m = summary["landing"]
    assert m["landed"] and m["impact_speed_m_s"] > 0 and m["touchdown_time_s"] > 0
    assert m["dynamic_amplification_factor"] == pytest.approx(1 + 0.25 * math.sqrt(100 / 20.32),
                                                              rel=1e-3)  # fmt: skip
    header = (out / "landing.csv").read_text().splitlines()[0].split(",")
    assert header[:3] == ["t_s", "x_m", "y_m"] and "rope_tension_N" in header
    assert (out / "landing.png").stat().st_size > 10_000 and (out / "landing.npz").exists()
    page = out / "landing_animation.html"
    assert page.stat().st_size > 100_000  # the recording's frames
    if chromium() is not None:
        dom, errors = open_in_chromium(page.as_uri(), tmp_path / "chromium")
        assert errors == [] and "<canvas" in dom


@pytest.mark.parametrize(
    "change, message",
    [
        ({"crane.luff_angle_deg": 30}, "beyond the lighter's deck"),
        ({"crane.luff_angle_deg": 85}, "short of the lighter's deck"),
        ({"landing.lighter.gap_m": -1.0}, r"landing\.lighter\.gap_m.*overlap"),
        ({"landing.routine.hover_height_m": -1.0}, r"landing\.routine\.hover_height_m"),
        ({"landing.hoist.winch_speed_m_s": 0.0}, r"landing\.hoist\.winch_speed_m_s"),
        ({"landing.routine.descent_speed_m_s": 1.0}, "above the winch's speed"),
        ({"landing.start_height_m": 80.0}, r"landing\.start_height_m"),
        ({"landing.container.mass_kg": 0.0}, r"landing\.container\.mass_kg"),
        ({"landing.lighter.rao": KeyError}, r"landing\.lighter\.rao: missing"),
        ({"landing.routine.mode": "drop"}, r"landing\.routine\.mode"),
        ({"landing.wind": {"mean_speed_m_s": -1.0}}, r"landing\.wind\.mean_speed_m_s"),
        ({"landing.gust": 1}, r"landing\.gust: unknown key"),
        ({"slew_deg": 0}, "over a side"),
        ({"boom": "pid"}, "boom: not with a landing"),
        ({"controller": {"type": "delayed_feedback", "gain": 0.1, "delay_s": 2.5},
          "landing.luff_drive": {"servo_gain_per_s": 0.0}},
         r"landing\.luff_drive\.servo_gain_per_s"),
        ({"sea": {"roll": {"amplitude_deg": 1.0, "frequency_hz": 0.1}}, "ship": KeyError,
          "slew_deg": KeyError},
         "landing: needs a sea state"),
    ],
)  # fmt: skip
def test_bad_landings_are_refused_by_their_key(change, message):
    with pytest.raises(ScenarioError, match=message):
        parse_scenario(_with(**change))
