"""The controller as a real-time component (``cranedrake.realtime``): the message set's
encoding and its refusal of a wrong message, and hardware in the loop without hardware: the
controller and the simulated crane in two simulators at real-time rate, in two threads, over
``memq://``, against the same crane run as one diagram; the difference shrinks with the
loop's latency."""

import numpy as np
import pytest
from drake import lcmt_drake_signal
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from cranedrake import params
from cranedrake.builders.crane import BoomDrive, build_crane_diagram
from cranedrake.params import ParameterError
from cranedrake.realtime.crane_loop import check_lcm_url, run_hil
from cranedrake.realtime.messages import COMMANDS, SENSORS, MessageDecoder, MessageEncoder
from cranedrake.realtime.supervisor import AUTO, crane_safety


def test_a_message_carries_its_channel_s_fields_and_a_wrong_one_is_refused():
    builder = DiagramBuilder()
    values = np.arange(SENSORS.size, dtype=float)
    source = builder.AddSystem(ConstantVectorSource(values))
    enc = builder.AddSystem(MessageEncoder(SENSORS))
    builder.Connect(source.get_output_port(), enc.get_input_port())
    diagram = builder.Build()
    ctx = diagram.CreateDefaultContext()
    ctx.SetTime(1.25)
    msg = enc.get_output_port().Eval(enc.GetMyContextFromRoot(ctx))
    assert tuple(msg.coord) == SENSORS.fields and msg.timestamp == 1_250_000
    np.testing.assert_array_equal(msg.val, values)
    dec = MessageDecoder(SENSORS, np.zeros(SENSORS.size))
    dctx = dec.CreateDefaultContext()
    dec.get_input_port().FixValue(dctx, lcmt_drake_signal())  # nothing has arrived
    np.testing.assert_array_equal(dec.GetOutputPort("value").Eval(dctx), np.zeros(SENSORS.size))
    assert dec.GetOutputPort("received").Eval(dctx)[1] == 0.0
    dec.get_input_port().FixValue(dctx, msg)
    np.testing.assert_array_equal(dec.GetOutputPort("value").Eval(dctx), values)
    np.testing.assert_array_equal(dec.GetOutputPort("received").Eval(dctx), [1.25, 1.0])
    wrong = MessageDecoder(COMMANDS, np.zeros(COMMANDS.size))
    wctx = wrong.CreateDefaultContext()
    wrong.get_input_port().FixValue(wctx, msg)
    with pytest.raises(ValueError, match="CRANEDRAKE_CRANE_COMMANDS: a message with fields"):
        wrong.GetOutputPort("value").Eval(wctx)
    with pytest.raises(ParameterError, match="default"):
        MessageDecoder(SENSORS, [0.0])


def test_hardware_in_the_loop_matches_the_one_diagram_within_what_the_latency_explains():
    """The T-ACS on the thesis's resonant motion under its law (k = 0.05, tau = 2.5 s), 4 s:
    the controller and the simulated crane each paced to real time (here at half its rate, so
    that the test keeps pace on two cores the rest of the suite is using) over memq://. The loop's
    latency (a command's publication less its sensor sample's time) is, in the median, at
    most a command and a sensor period (measured: one command period at 10 ms; 2-5 ms at
    2 ms, as the two threads meet), and the crane's swing follows the one diagram's within
    1.5 % of its peak at 5 ms sensors and 10 ms commands (measured 0.66 % over these 4 s, 0.34 %
    over 6 s, on the machine of 2026-12-24; 0.70 % to 1.23 % over twelve runs on the machine
    of 2026-12-25, the same before and after the 3-D crane's loop joined: where the two
    threads' clocks start within a sensor period of each other moves which sample each
    command is computed from, a delay of up to a sensor period more), and in proportion to
    the latency below it: at 2.5 ms and 5 ms about half (measured 0.52 of it; 0.07 % over 6 s
    at 1 ms and 2 ms)."""
    crane, law = params.tacs1(), params.TACS_CONTROL
    motion = params.tacs1_resonant_motion(crane)
    horizon = 4.0
    ref = build_crane_diagram(crane, motion, law, BoomDrive.PID, log_period=0.005).simulate(horizon)
    peak = np.max(np.abs(ref.theta))
    diffs = []
    for sensor, command in ((0.005, 0.01), (0.0025, 0.005)):
        # at half real-time: the test shares two cores with the rest of the suite; the
        # watchdog at 20 ms in both (it counts sensor periods), as the latency is tested here
        safety = crane_safety(crane, sensor_period=sensor, watchdog_periods=int(0.02 / sensor))
        hil = run_hil(crane, motion, law, horizon, realtime_rate=0.5, sensor_period=sensor,
                      command_period=command, safety=safety)  # fmt: skip
        assert np.all(hil.modes() == AUTO)
        assert hil.latency.size >= 0.95 * horizon / command  # (nearly) every command seen
        assert np.median(hil.latency) <= command + sensor + 1e-9
        assert np.all(hil.latency >= 0.0)
        diffs.append(np.max(np.abs(np.interp(ref.t, hil.t, hil.theta) - ref.theta)) / peak)
        assert set(hil.rate_achieved) == {"controller", "crane"}
    assert diffs[0] < 0.015
    # in proportion to the latency: half (0.52 measured); the margin is the two threads'
    # meeting times, which the loaded machine moves by a sensor period or two
    assert diffs[1] < 0.75 * diffs[0]


def test_the_lcm_url_is_in_process_or_a_users_network():
    check_lcm_url("memq://")
    with pytest.raises(ParameterError, match="lcm_url"):
        check_lcm_url("tcp://10.0.0.1:7667")
