"""The computed-torque boom drive (eq 5.15, Fig 5.5a)."""

import math

import numpy as np
import pytest
from pydrake.systems.framework import DiagramBuilder

from cranedrake import params
from cranedrake.builders import BoomDrive, build_crane_diagram
from cranedrake.files.scenario import parse_scenario
from cranedrake.systems import (
    BoomCargoPlant,
    ComputedTorqueDrive,
    boom_cargo_accelerations,
    computed_torque,
    holding_torque,
)


def test_the_torque_gives_the_commanded_acceleration_exactly():
    """Whatever the state and the ship's motion, the plant driven by the computed torque
    accelerates its boom at a_d = beta_r'' + k_d (beta_r' - beta') + k_p (beta_r - beta)."""
    rng = np.random.default_rng(4)
    for crane in (params.tacs1(), params.scale_model()):
        p = crane.numbers
        for _ in range(20):
            q, v = tuple(rng.uniform(-0.5, 0.5, 2) + (0.6, 0.0)), tuple(rng.uniform(-0.3, 0.3, 2))
            ref = tuple(rng.uniform(-1, 1, 3) * (0.1, 0.05, 0.02) + (0.6, 0.0, 0.0))
            roll, heave, sway = (tuple(rng.uniform(-1, 1, 3) * s) for s in (0.02, 0.3, 0.2))
            k_p, k_d = 4.0, 3.0
            tau = computed_torque(q, v, ref, roll, heave, sway, p, k_p, k_d)
            bdd, _ = boom_cargo_accelerations(q, v, roll, heave, tau, p, sway)
            a_d = ref[2] + k_d * (ref[1] - v[0]) + k_p * (ref[0] - q[0])
            assert bdd == pytest.approx(a_d, rel=1e-9, abs=1e-9)


def test_at_rest_it_is_the_holding_torque():
    crane = params.tacs1()
    beta, theta = crane.boom.luff_angle, 0.1
    still = (0.0, 0.0, 0.0)
    tau = computed_torque(
        (beta, theta), (0.0, 0.0), (beta, 0.0, 0.0), still, still, still, crane.numbers, 1.0, 2.0
    )
    assert tau == pytest.approx(holding_torque(beta, theta, crane), rel=1e-12)


def test_the_system_converts_to_autodiff_and_names_its_ports():
    crane = params.tacs1()
    drive = ComputedTorqueDrive(crane)
    ad = drive.ToAutoDiffXd()
    assert ad.num_input_ports() == 6
    assert drive.GetOutputPort("boom_torque").size() == 1
    context = drive.CreateDefaultContext()
    for name, value in (
        ("boom_reference", [0.5, 0.0, 0.0]),
        ("boom_state", [0.5, 0.0]),
        ("cable_state", [0.0, 0.0]),
        ("roll", [0.0] * 3),
        ("heave", [0.0] * 3),
        ("sway", [0.0] * 3),
    ):
        drive.GetInputPort(name).FixValue(context, value)
    assert drive.torque_output.Eval(context)[0] == pytest.approx(holding_torque(0.5, 0.0, crane))
    with pytest.raises(ValueError, match="pole_over_omega0 must be in"):
        ComputedTorqueDrive(crane, pole_over_omega0=0.0)
    # The plant's cable_state port reads the state alone (no algebraic loop through it).
    plant = BoomCargoPlant(crane)
    builder = DiagramBuilder()
    builder.AddSystem(plant)
    pc = plant.CreateDefaultContext()
    plant.set_state(pc, 0.5, 0.2, 0.0, -0.1)
    assert list(plant.cable_state_output.Eval(pc)) == [0.2, -0.1]


def test_against_the_pid_on_fig_6_5_and_6_7():
    """On ideal sensors the computed torque cancels the roll at the tip almost exactly (Fig
    6.5's sea: the swing stays near 0 where the PID's tracking lets 4e-3 rad through), and a
    released swing decays as the ideal boom's (Fig 6.7)."""
    crane, law = params.tacs1(), params.TACS_CONTROL
    sea = params.tacs1_resonant_motion(crane)
    peak = {}
    for drive in (BoomDrive.PID, BoomDrive.COMPUTED_TORQUE):
        run = build_crane_diagram(crane, sea, law, drive).simulate(60.0)
        peak[drive] = float(np.max(np.abs(run.theta)))
    assert peak[BoomDrive.COMPUTED_TORQUE] < 1e-6 < 1e-3 < peak[BoomDrive.PID]
    still = params.ShipMotion()
    release = {
        d: build_crane_diagram(crane, still, law, d).simulate(60.0, theta0=0.3)
        for d in (BoomDrive.IDEAL, BoomDrive.COMPUTED_TORQUE)
    }
    ideal, ct = release[BoomDrive.IDEAL], release[BoomDrive.COMPUTED_TORQUE]
    assert np.max(np.abs(ct.theta - ideal.theta)) < 1e-4  # measured 4.3e-5 rad (60 s)


def test_a_scenario_chooses_it():
    data = {
        "name": "ct",
        "crane": {"preset": "tacs1"},
        "sea": {"resonant": {}},
        "controller": {"type": "delayed_feedback", "gain": 0.05, "delay_s": 2.5},
        "boom": "computed_torque",
        "horizon_s": 10,
    }
    scenario = parse_scenario(data)
    assert scenario.boom is BoomDrive.COMPUTED_TORQUE
    assert (
        parse_scenario(
            dict(
                data,
                platform=True,
                crane={"preset": "scale_model"},
                controller=dict(data["controller"], gain=0.5, delay_s=0.55, sample_period_s=0.005),
            )
        ).boom
        is BoomDrive.COMPUTED_TORQUE
    )
    with pytest.raises(ValueError, match="boom: on the platform"):
        parse_scenario(dict(data, platform=True, boom="ideal"))
    assert math.isfinite(scenario.horizon)
