"""The public AddXxx parts: a diagram a user wires from them runs exactly as the builder's."""

import numpy as np
from pydrake.systems.framework import DiagramBuilder

from cranedrake import params
from cranedrake.builders import (CABLE, AddBoomCargoPlant, AddBoomPid, AddBoomReference,
                                 AddCableDelay, AddLoggers, AddShipMotion, BoomDrive,
                                 build_crane_diagram, fill_delay_line, run_simulation,
                                 start_boom_on_reference)
from cranedrake.record import RunRecord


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
    fill_delay_line(context, delay, law, 0.2)
    start_boom_on_reference(context, plant, reference, pid, crane, crane.pid.ki, 0.2)
    handles = build_crane_diagram(crane, motion, law, BoomDrive.PID)
    simulator = run_simulation(diagram, context, 5.0, handles.default_config())
    mine = RunRecord.from_loggers(loggers, simulator.get_context(), 5.0)
    theirs = handles.simulate(5.0, theta0=0.2)
    np.testing.assert_array_equal(mine.theta, theirs.theta)
    assert diagram.GetSubsystemByName("cable_delay") is delay
