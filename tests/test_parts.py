"""The public AddXxx parts: a diagram a user wires from them runs exactly as the builder's."""

import numpy as np
import pytest
from pydrake.systems.framework import DiagramBuilder

from cranedrake import params
from cranedrake.builders import (
    CABLE,
    AddBoomCargoPlant,
    AddBoomPid,
    AddBoomReference,
    AddCableDelay,
    AddLoggers,
    AddShipMotion,
    BoomDrive,
    build_crane_diagram,
    fill_delay_line,
    run_simulation,
    simulator_config,
    start_boom_on_reference,
)
from cranedrake.files.record import RunRecord


def test_a_user_wired_crane_matches_the_builder_bit_for_bit():
    crane, law = params.scale_model(), params.SCALE_CONTROL
    motion = params.scale_model_resonant_motion()
    builder = DiagramBuilder()
    ship = AddShipMotion(builder, motion)
    plant = AddBoomCargoPlant(builder, crane, ship)
    law_system, reference = AddBoomReference(builder, crane, law, ship.roll_output)
    delay = AddCableDelay(builder, law, plant.cable_output, law_system)
    pid = AddBoomPid(builder, crane.pid, reference, plant.boom_state_output)
    builder.Connect(pid.get_output_port_control(), plant.torque_input)
    loggers = AddLoggers(builder, {"cable": (plant.cable_output, CABLE)}, law.sample_period)
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    fill_delay_line(context, delay, 0.2)
    start_boom_on_reference(context, plant, reference, pid, crane, crane.pid.ki, 0.2)
    handles = build_crane_diagram(crane, motion, law, BoomDrive.PID)
    simulator = run_simulation(diagram, context, 5.0, handles.default_config())
    mine = RunRecord.from_loggers(loggers, simulator.get_context(), 5.0)
    theirs = handles.simulate(5.0, theta0=0.2)
    np.testing.assert_array_equal(mine.theta, theirs.theta)
    assert diagram.GetSubsystemByName("cable_delay") is delay


@pytest.mark.parametrize(
    "scheme, accuracy, tolerance",
    [
        ("runge_kutta2", None, 5e-6),
        ("runge_kutta2", 1e-6, 5e-6),
        ("explicit_euler", None, 2e-3),
        ("runge_kutta3", 1e-7, 1e-6),
        ("runge_kutta5", 1e-7, 1e-6),
        ("radau3", 1e-6, 1e-5),
    ],
)
def test_every_integration_scheme_runs_the_crane(scheme, accuracy, tolerance):
    """Fixed-step schemes (RK2, Euler) run with or without an accuracy (Drake ignores it for
    a scheme without error estimation), the error-controlled ones at theirs. Against RK3 at
    fixed steps of 0.01 s, Fig 6.5's first 20 s from 0.01 rad agree as each scheme's order
    allows: measured 1.5e-6 rad for RK2, 8.2e-4 rad for Euler (first order) at 0.01 s."""
    crane, law = params.tacs1(), params.TACS_CONTROL
    handles = build_crane_diagram(crane, params.tacs1_resonant_motion(crane), law, BoomDrive.PID)
    run = handles.simulate(20.0, theta0=0.01, config=simulator_config(scheme, 0.01, accuracy))
    reference = handles.simulate(
        20.0, theta0=0.01, config=simulator_config("runge_kutta3", 0.01, None)
    )
    assert np.max(np.abs(run.theta - reference.theta)) < tolerance
