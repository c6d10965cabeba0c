"""Wind on the 3-D crane's cargo (issue 28): the NPD model's formulas by hand, the gusts'
realisation against the spectrum's integral, the steady deflection against the force balance,
the drag's damping against its derivative, the lanes against the diagram in gusts, and the bad
inputs by name."""

import math
from dataclasses import replace

import numpy as np
import pytest
from conftest import with_changes
from scipy.integrate import quad

from cranedrake import params, seas
from cranedrake.builders.crane3d import build_crane3d_diagram
from cranedrake.builders.parts import simulator_config
from cranedrake.files.scenario import ScenarioError, parse_scenario
from cranedrake.lanes.crane3d import run_batch3d
from cranedrake.lanes.crane3d_inputs import Lane3d
from cranedrake.lanes.planar import HAVE_NUMBA
from cranedrake.params.wind import FROYA_BAND_HZ, CargoDrag, Wind, container_drag
from cranedrake.physics.wind import (
    SPEED_EPSILON,
    cargo_air_force,
    froya_spectrum,
    mean_wind_speed,
    turbulence_intensity,
    wind_axes,
)
from cranedrake.seas.ship_motion import STARBOARD, calm, crane_motion
from cranedrake.seas.wind import wind_components
from cranedrake.systems.crane3d_plant import Crane3dPlant


def test_the_npd_formulas_by_hand():
    """DNV-RP-C205 2.3.6.5 at U_0 = 20 m/s, z = 10 m, f = 0.01 Hz, worked by hand:
    f~ = 172 x 0.01 x 2^-0.75 = 1.02275, 1 + f~^0.468 = 2.010584, its power 5/(3 x 0.468) =
    3.561254 is 12.0286, S = 320 x 4 / 12.0286 = 106.41 m^2/s^2/Hz; the profile's C at 20 m/s
    is 5.73e-2 sqrt(3.96) = 0.114027, U(25 m) = 20 (1 + C ln 2.5) = 22.0896 m/s; ISO's I_u at
    10 m, 20 m/s is 0.06 x 1.86 = 0.1116."""
    assert froya_spectrum(0.01, 20.0, 10.0) == pytest.approx(106.41, rel=2e-4)
    assert mean_wind_speed(20.0, 10.0) == 20.0
    assert mean_wind_speed(20.0, 25.0) == pytest.approx(22.0896, rel=1e-5)
    assert turbulence_intensity(20.0, 10.0) == pytest.approx(0.1116, rel=1e-12)
    # the spectrum falls as f^-5/3 far above its peak (Kolmogorov's inertial range)
    hi = froya_spectrum(np.array([100.0, 1000.0]), 20.0, 10.0)
    assert math.log10(hi[0] / hi[1]) == pytest.approx(5.0 / 3.0, rel=0.02)


def test_the_gusts_carry_the_spectrum_s_variance_about_the_mean():
    """Over FROYA_BAND_HZ the components' variance is the spectrum's integral (the jittered
    log bins, 120 of them, within 0.5 %); the series' mean is U(z) along the heading; the band
    holds 0.97-1.24 of the variance of ISO's I_u (measured here at 10 m/s, 25 m: 1.23), as the
    docs say: the two are separate fits."""
    u0, z = 10.0, 25.0
    integral = quad(lambda f: froya_spectrum(f, u0, z), *FROYA_BAND_HZ, limit=200)[0]
    wind = Wind(u0, heading=math.radians(270.0), height=z)
    comps = wind_components(wind, STARBOARD)
    assert comps.gust_variance() == pytest.approx(integral, rel=5e-3)
    iso = (turbulence_intensity(u0, z) * mean_wind_speed(u0, z)) ** 2
    assert 1.1 < integral / iso < 1.35
    # from starboard onto a crane over the starboard side: inboard, along -x
    t = np.arange(0.0, 3 * 3600.0, 0.5)
    v = comps.velocity(t)
    assert np.allclose(v[1:], 0.0, atol=1e-12 * u0)
    assert np.mean(v[0]) == pytest.approx(-mean_wind_speed(u0, z), rel=0.02)
    # another seed, other gusts; steady: the mean alone
    other = wind_components(replace(wind, seed=1), STARBOARD)
    assert not np.allclose(other.velocity(t[:100]), v[:, :100])
    steady = wind_components(replace(wind, spectrum="steady"), STARBOARD)
    assert steady.omega.tolist() == [0.0] and steady.gust_variance() == 0.0


def test_the_wind_s_axes_follow_the_seas_headings():
    """Toward the bow (0) the wind blows -z (the crane's z is aft); toward starboard (90)
    outboard, +x; in a crane plane over the bow (plane 0) toward the bow is outboard."""
    assert np.allclose(wind_axes(0.0, STARBOARD), (0.0, 0.0, -1.0), atol=1e-15)
    assert np.allclose(wind_axes(math.pi / 2, STARBOARD), (1.0, 0.0, 0.0), atol=1e-15)
    assert np.allclose(wind_axes(0.0, 0.0), (1.0, 0.0, 0.0), atol=1e-15)


def _damped_crane(slew_angle=0.0):
    """The T-ACS 3-D crane with its container's drag and a damped cable (mu 0.05 /s, so that
    a steady deflection settles within the test's horizon)."""
    crane = params.tacs1_3d(slew_angle=slew_angle)
    cargo = replace(crane.crane.cargo, damping=0.05)
    return replace(crane, crane=replace(crane.crane, cargo=cargo), drag=container_drag())


@pytest.mark.parametrize("heading_deg, plane", [(270.0, "in"), (0.0, "out")])
def test_a_steady_wind_holds_the_cargo_at_the_force_balance(heading_deg, plane):
    """The cargo at rest in a steady wind hangs where the rope balances weight and drag:
    in the crane's plane (a beam wind on a crane outboard) tan theta = F / (m g) with
    F = rho C_D A_side U^2 / 2; across it (a head wind) tan phi_c = F / (m g) with the end's
    area. The cargo still: the drag is the wind's alone."""
    crane = _damped_crane()
    wind = Wind(15.0, heading=math.radians(heading_deg), spectrum="steady")
    run = build_crane3d_diagram(crane, calm(), wind=wind_components(wind)).simulate(200.0)
    u = mean_wind_speed(15.0, wind.height)
    k_r, k_t, _ = crane.drag.coefficients
    weight = crane.crane.cargo.mass * crane.crane.cargo.gravity
    late = run.t > 170.0
    if plane == "in":
        expected = -math.atan(k_r * u * u / weight)  # inboard: theta negative
        assert np.mean(run.theta[late]) == pytest.approx(expected, rel=2e-3)
        assert np.max(np.abs(run.phi)) < 1e-9
    else:
        expected = -math.atan(k_t * u * u / weight)  # toward the bow: -z, phi_c negative
        assert np.mean(run.phi[late]) == pytest.approx(expected, rel=2e-3)
        assert np.max(np.abs(run.theta[late])) < 1e-3 * abs(expected)
    assert np.ptp(run.theta[late]) + np.ptp(run.phi[late]) < 1e-3 * abs(expected)
    # the same wind, twice as fast: four times the force
    fast = build_crane3d_diagram(
        crane, calm(), wind=wind_components(replace(wind, mean_speed=30.0))
    ).simulate(200.0)
    angle = fast.theta if plane == "in" else fast.phi
    u2 = mean_wind_speed(30.0, wind.height)
    k = k_r if plane == "in" else k_t
    assert np.mean(angle[late]) == pytest.approx(-math.atan(k * u2 * u2 / weight), rel=2e-3)


def test_the_drag_damps_at_its_derivative_and_is_zero_without_area():
    """dF/dv across the flow at the mean wind U is -k U (the quadratic law's), along it -2 k U
    (AutoDiffXd through ``cargo_air_force``, against the closed form); no area, no force."""
    from pydrake.autodiffutils import AutoDiffXd

    u, k = 12.0, 9.5
    v = [AutoDiffXd(0.0, np.eye(3)[i]) for i in range(3)]
    force = cargo_air_force((-u, 0.0, 0.0), v, 0.0, k, k, k)
    assert float(force[0].value()) == pytest.approx(-k * u * u, rel=1e-9)
    along, across = force[0].derivatives()[0], force[2].derivatives()[2]
    assert along == pytest.approx(-2.0 * k * u, rel=1e-9)
    assert across == pytest.approx(-k * u, rel=1e-9)
    assert cargo_air_force((20.0, 0.0, 5.0), (0.0, 0.0, 0.0), 0.3, 0.0, 0.0, 0.0) == (0, 0, 0)
    # regularised at rest: finite, and the force there below 1e-8 N
    still = cargo_air_force((0.0, 0.0, 0.0), v, 0.0, k, k, k)
    assert all(np.all(np.isfinite(f.derivatives())) for f in still)
    assert abs(k * SPEED_EPSILON**2) < 1e-6


def test_the_plant_with_its_wind_port_converts_and_linearises():
    """The 3-D plant in a wind converts to AutoDiffXd and gives the double path's
    derivatives; unconnected, its wind port is still air."""
    crane = replace(params.tacs1_3d(), drag=container_drag())
    plant = Crane3dPlant(crane)
    ad = plant.ToAutoDiffXd()
    values = []
    for system in (plant, ad):
        context = system.CreateDefaultContext()
        for port in range(system.num_input_ports()):
            system.get_input_port(port).FixValue(
                context, np.zeros(system.get_input_port(port).size())
            )
        system.GetInputPort("hoist").FixValue(context, [27.0, 0.0, 0.0])
        system.GetInputPort("wind").FixValue(context, [-14.0, 0.0, 3.0])
        x = np.array([0.0, 0.6, 0.01, -0.02, 0.0, 0.0, 0.0, 0.0])
        context.SetContinuousState(x)
        d = system.EvalTimeDerivatives(context).CopyToVector()
        values.append(np.array([float(getattr(v, "value", lambda v=v: v)()) for v in d]))
    assert np.allclose(values[0], values[1], rtol=1e-9, atol=1e-12)
    # the wind moves the cable; unconnected, it is still air
    context = plant.CreateDefaultContext()
    for port in range(plant.num_input_ports()):
        if plant.get_input_port(port).get_name() != "wind":
            plant.get_input_port(port).FixValue(
                context, np.zeros(plant.get_input_port(port).size())
            )
    plant.GetInputPort("hoist").FixValue(context, [27.0, 0.0, 0.0])
    context.SetContinuousState(np.array([0.0, 0.6, 0.01, -0.02, 0.0, 0.0, 0.0, 0.0]))
    still = plant.EvalTimeDerivatives(context).CopyToVector()
    assert abs(still[6] - values[0][6]) > 1e-4


@pytest.mark.skipif(not HAVE_NUMBA, reason="numba is not installed")
def test_lanes_match_the_diagram_in_gusts():
    """A lane in an irregular sea and NPD gusts, the luff and slew laws on, equals the Drake
    diagram stepped alike to 1e-6 rad over 100 s (the wind's components ride with the sea's);
    the wind changes the swing (against the same lane in still air)."""
    h = 0.05
    crane = replace(params.tacs1_3d(slew_angle=0.3), drag=container_drag())
    sea = seas.SeaState(hs=1.5, tp=9.0, heading=math.radians(120), components=40, seed=3)
    motion = crane_motion(sea, seas.tacs1_proxy(), params.TACS_CRANE2_POSITION)
    wind = wind_components(Wind(14.0, heading=math.radians(200.0), components=60, seed=4))
    c = crane.crane.cargo
    tau = round(0.25 * c.period / h) * h
    law = params.SwingFeedback(
        params.DelayedFeedback(0.1, tau, h), params.DelayedFeedback(0.05, tau, h)
    )
    lanes = [Lane3d(crane, motion, law, wind=wind), Lane3d(crane, motion, law)]
    batch = run_batch3d(lanes, 100.0, sample_period=h, history_every=1)
    run = build_crane3d_diagram(crane, motion, law, log_period=h, wind=wind).simulate(
        100.0, config=simulator_config("runge_kutta3", h, None)
    )
    assert np.max(np.abs(batch.theta[0] - run.theta)) < 1e-6
    assert np.max(np.abs(batch.phi[0] - run.phi)) < 1e-6
    assert np.max(np.abs(batch.theta[0] - batch.theta[1])) > 1e-3


BASE = {
    "name": "windy",
    "crane": {"preset": "tacs1"},
    "sea": {"spectrum": "jonswap", "hs_m": 1.0, "tp_s": 9.0, "heading_deg": 90, "seed": 2},
    "horizon_s": 30,
    "crane3d": {"wind": {"mean_speed_m_s": 12.0, "components": 20}},
}


def test_a_scenario_s_wind_blows_along_its_sea_and_runs():
    """``crane3d.wind``: the container's drag on the crane, the wind along the sea's heading
    with its seed unless given; a short run moves the cargo."""
    from cranedrake.files.simulate import run_once

    scenario = parse_scenario(BASE)
    assert scenario.crane3d.drag == container_drag()
    expected = wind_components(Wind(12.0, heading=math.radians(90), components=20, seed=2))
    assert np.allclose(scenario.wind.c, expected.c) and np.allclose(
        scenario.wind.omega, expected.omega
    )
    areas = parse_scenario(with_changes(BASE, **{"crane3d.wind.drag_areas_m2": [1.0, 2.0, 3.0]}))
    assert areas.crane3d.drag == CargoDrag(1.0, 2.0, 3.0)
    run = run_once(scenario)
    assert np.max(np.abs(run.theta)) > 1e-4


@pytest.mark.parametrize(
    "changes, message",
    [
        ({"crane3d.wind.mean_speed_m_s": KeyError}, r"^crane3d.wind.mean_speed_m_s: missing"),
        ({"crane3d.wind.mean_speed_m_s": -3}, r"^crane3d.wind.mean_speed_m_s = -3.0: .*\[0, 60\]"),
        ({"crane3d.wind.height_m": 0}, r"^crane3d.wind.height_m = 0.0: .*\[1, 200\] m"),
        ({"crane3d.wind.spectrum": "kaimal"}, r"^crane3d.wind.spectrum: expected one of"),
        ({"crane3d.wind.components": 0}, r"^crane3d.wind.components = 0: .*\[1, 2000\]"),
        ({"crane3d.wind.drag_coefficient": 0}, r"^crane3d.wind.drag_coefficient = 0.0: .*\(0, 3\]"),
        (
            {"crane3d.wind.drag_areas_m2": [1.0, 2.0]},
            r"^crane3d.wind.drag_areas_m2: expected three",
        ),
        (
            {"crane3d.wind.drag_areas_m2": [1.0, -2.0, 0.0]},
            r"^crane3d.wind.drag_areas_m2 = .*\[0, 1000\]",
        ),
    ],
)
def test_bad_winds_are_refused_by_their_key(changes, message):
    with pytest.raises(ScenarioError, match=message):
        parse_scenario(with_changes(BASE, **changes))


def test_bad_wind_parameters_name_the_field():
    with pytest.raises(params.ParameterError, match="wind mean_speed must be in"):
        Wind(float("nan"))
    with pytest.raises(params.ParameterError, match="air_density"):
        CargoDrag(air_density=0.0)
    with pytest.raises(params.ParameterError, match="drag must be a params.wind.CargoDrag"):
        replace(params.tacs1_3d(), drag=1.0)
    with pytest.raises(params.ParameterError, match="lane wind"):
        Lane3d(params.tacs1_3d(), calm(), wind=Wind(3.0))


STUDY_3D = """
name: windy3d
crane: {preset: tacs1, damping_per_s: 0.001}
model: 3d
crane3d:
  wind: {mean_speed_m_s: 10, components: 20, seed: 5}
grid:
  hs_step_m: 0.5
  hs_max_m: 1.0
  tp_s: {from_s: 7.5, to_s: 10, step_s: 2.5}
  headings_deg: [90, 135]
  components: 40
duration_s: 60
seeds: 2
sample_period_s: 0.05
controllers:
  - {name: uncontrolled, type: none}
criteria:
  significant_swing_deg: [2, 5]
"""


def test_a_3d_study_s_lanes_take_the_wind_along_each_heading_s_sea():
    """A study's ``crane3d.wind``: the container's drag on its crane, and each lane the wind
    of its heading (heading_deg null: along the sea) and of its seed (the wind's plus the
    sea's), the same at every Hs."""
    import yaml

    from cranedrake import operability as op
    from cranedrake.operability.file import parse_study

    study = parse_study(yaml.safe_load(STUDY_3D), "")
    assert study.crane3d.drag == container_drag() and study.wind_along_sea
    lanes = op.OperabilityLanes(study, op.feedback_table(study, None))
    every = lanes.lanes(0, len(lanes))
    shape = study.shape  # controller, heading, tp, seed, hs
    for index, lane in enumerate(every):
        _, j, _, s, _ = np.unravel_index(index, shape)
        heading = study.grid.headings[j]
        expected = wind_components(
            Wind(10.0, heading=heading, components=20, seed=5 + int(s)), STARBOARD
        )
        assert np.array_equal(lane.wind.c, expected.c)
    fixed = parse_study(
        yaml.safe_load(STUDY_3D.replace("seed: 5}", "seed: 5, heading_deg: 270}")), ""
    )
    assert not fixed.wind_along_sea
    assert fixed.unit_wind(0, 0).c[0, 0].real < 0  # from starboard: inboard
