"""The wind on the landing's container (issue 28: "available to every 3-D scenario and study,
not only to landings", and to the landings too): the steady wind's deflection against the
closed form from the container's drag area, held through the lowering (the start is at the
balance, no start-up swing), the lanes against the diagram in the NPD gusts with and without
the swing law, and the scenario's and the study's keys."""

import math
from dataclasses import replace

import numpy as np
import pytest
from test_landing_routine import FAST, HOIST, _sea, _tables

from cranedrake.builders.landing import LandingScene, mean_wind_deflection, simulate_landing
from cranedrake.files.scenario import load_scenario, parse_scenario
from cranedrake.files.yaml_strict import load_yaml_file
from cranedrake.landing.study import landing_wind_for
from cranedrake.lanes.landing import STEP, LandingLane, run_landing_lanes
from cranedrake.params.landing import Container, landing_numbers
from cranedrake.params.wind import AIR_DENSITY, BOX_DRAG_COEFFICIENT, Wind, container_drag
from cranedrake.physics.landing import rope_angle
from cranedrake.physics.wind import mean_wind_speed
from cranedrake.units import THESIS_GRAVITY

#: A 25 m/s wind at 10 m blowing toward port: across the crane's plane over the starboard
#: side, inboard (-x).
STEADY = Wind(25.0, heading=1.5 * math.pi, spectrum="steady")


def test_a_steady_wind_deflects_the_container_to_its_closed_form_and_holds_it():
    """Still ships, the naive lowering: the rope's angle is atan(-k_r U^2 / (m g)) from the
    start to the touchdown (k_r = rho C_D L H / 2, U the mean at the cargo's 25 m), within
    0.2 % and with no swing about it (the start is at the balance)."""
    still, _ = _tables()
    c = Container()
    u = mean_wind_speed(STEADY.mean_speed, STEADY.height)
    k_r = 0.5 * AIR_DENSITY * BOX_DRAG_COEFFICIENT * c.length * c.height
    want = math.atan(-k_r * u * u / (c.mass * THESIS_GRAVITY))
    p = landing_numbers(c, HOIST, THESIS_GRAVITY, container_drag(c))
    assert mean_wind_deflection((-u, 0.0), p) == pytest.approx(want, rel=1e-6)
    naive = replace(FAST, mode="naive")
    rec = simulate_landing(_sea(), still, still, 20.0, LandingScene(start_height=8.0),
                           hoist=HOIST, routine=naive, wind=STEADY)  # fmt: skip
    before = rec.loads[1] == 0.0
    theta, _ = rope_angle(*rec.state[:4], *rec.tip)
    assert math.degrees(abs(want)) > 1.0  # a deflection worth measuring
    np.testing.assert_allclose(theta[before], want, rtol=2e-3)


@pytest.fixture(scope="module")
def setup():
    return load_scenario("scenarios/tacs_landing_ss3_swing_law.yaml").landing


@pytest.mark.parametrize("with_law", [False, True])
def test_a_windy_lane_is_the_diagram_stepped_alike(setup, with_law):
    """20 m/s with the NPD gusts from starboard, the routine with heave compensation, 30 s of
    the shipped scene, the boom held or luffed by the law: the lane's record is the diagram's
    at the same fixed step to round-off (measured: 1.5e-11 m held, 4.9e-12 m with the law)."""
    wind = Wind(20.0, heading=1.5 * math.pi, seed=3)
    swing = setup.swing if with_law else None
    routine = replace(setup.routine, mode="routine_ahc")
    lane = LandingLane(replace(setup.sea, seed=1), setup.crane_table, setup.lighter_table,
                       setup.scene, setup.container, setup.hoist, routine, swing, wind)  # fmt: skip
    _, (rec,) = run_landing_lanes([lane], 30.0, keep=True)
    ref = simulate_landing(lane.sea, lane.crane, lane.lighter, 30.0, lane.scene, lane.container,
                           lane.hoist, routine, step=STEP, swing=swing, wind=wind)  # fmt: skip
    np.testing.assert_allclose(rec.state, ref.state, rtol=0, atol=1e-8)
    np.testing.assert_allclose(rec.tip, ref.tip, rtol=0, atol=1e-8)
    assert np.array_equal(rec.phase, ref.phase)
    # the wind is felt: the rope leans off the still air's plumb start
    theta, _ = rope_angle(*rec.state[:4], *rec.tip)
    assert abs(theta[0]) > math.radians(0.3)


def test_the_scenario_s_wind_and_the_study_s_seeds_and_headings():
    """``landing.wind`` is the 3-D crane's wind section on the landing's own container; a null
    heading follows the sea, and in a study each landing's seed replaces the wind's and a
    heading turns it with the sea."""
    data = load_yaml_file("scenarios/tacs_landing_ss3.yaml")
    data["landing"]["container"] = {"length_m": 12.192}  # a 40 ft box: twice the side area
    data["landing"]["wind"] = {"mean_speed_m_s": 15.0, "spectrum": "steady"}
    s = parse_scenario(data).landing
    assert s.wind.mean_speed == 15.0 and s.wind.heading == pytest.approx(s.sea.heading)
    assert s.wind_along_sea and s.drag == container_drag(s.container)
    assert s.drag.area_radial == pytest.approx(2 * container_drag().area_radial, rel=1e-3)
    turned = replace(s.sea, heading=0.5)
    w = landing_wind_for(s, turned, 4)
    assert w.seed == 4 and w.heading == 0.5
    data["landing"]["wind"]["heading_deg"] = 200.0
    fixed = parse_scenario(data).landing
    assert landing_wind_for(fixed, turned, 4).heading == pytest.approx(math.radians(200.0))
