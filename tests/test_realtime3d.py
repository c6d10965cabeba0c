"""The 3-D crane as a real-time component (issue 29): its message set, one safety layer per
drive, hardware in the loop over memq:// against the one diagram, the watchdog's hold of both
drives, the log's replay, and the scenario's ``realtime`` section on a ``crane3d`` crane."""

import math
from pathlib import Path

import numpy as np
import pytest
import yaml
from conftest import with_changes
from test_realtime_programs import _two_programs

from cranedrake import params
from cranedrake.builders.crane3d import OperatorCommands, build_crane3d_diagram
from cranedrake.builders.operator import Move
from cranedrake.files.scenario import ScenarioError, load_scenario, parse_scenario
from cranedrake.params import ParameterError
from cranedrake.params.crane3d import SwingFeedback
from cranedrake.realtime.crane3d_loop import check_realtime_3d, crane3d_safety, run_hil3d
from cranedrake.realtime.message_log import MessageLog, replay
from cranedrake.realtime.messages import CRANE3D, SENSORS_3D
from cranedrake.realtime.supervisor import (
    AUTO,
    HOLD,
    OPERATOR,
    REFUSED,
    S_MODE,
    S_REF,
    refusal_text,
    start_state,
    supervise,
)
from cranedrake.systems.crane3d_plant import SHIP_PORTS

LAW = params.DelayedFeedback(gain=0.05, delay=2.5, sample_period=0.05)


def _oblique(crane):
    """Roll and pitch 1 deg at the pendulum's frequency a quarter period apart, heave at
    twice it (``figures.crane3d``'s resonant oblique sea)."""
    from cranedrake.figures.crane3d import oblique_resonant_motion

    return oblique_resonant_motion(crane.crane)


def test_the_3d_message_set_names_every_sensor_and_both_drives():
    """33 sensor fields (the cable in and out of the plane, both encoders, the hoist, the MRU's
    six motions with their rates, each drive's reported torque), each with a unit; the
    commands carry each drive's torque and hold."""
    assert SENSORS_3D.size == 13 + 3 * len(SHIP_PORTS) + 2 == 33
    assert SENSORS_3D.units[CRANE3D.drive_torque("slew")] == "N m"
    assert SENSORS_3D.fields[:6] == ("theta", "theta_dot", "theta_ddot", "phi", "phi_dot",
                                     "phi_ddot")  # fmt: skip
    assert SENSORS_3D.units[SENSORS_3D.fields.index("heave_acceleration")] == "m/s^2"
    assert SENSORS_3D.units[SENSORS_3D.fields.index("yaw_rate")] == "rad/s"
    for axis in ("slew", "luff"):
        assert CRANE3D.commands.fields[CRANE3D.torque(axis)] == f"{axis}_torque"
        assert CRANE3D.commands.fields[CRANE3D.hold(axis)] == f"{axis}_hold"
    assert SENSORS_3D.fields[CRANE3D.encoder("slew")] == "sigma"


def test_the_slew_supervisor_keeps_the_slew_s_range_and_rate_and_refuses_on_sigma():
    """The slew's supervisor on the 3-D channel: a law asking 0.5 rad/s is held at the slew
    drive's rate, a law beyond the slew range stops at its end, and a first message whose
    slew encoder is outside the range is refused by the field's name."""
    crane = params.tacs1_3d()
    safety = crane3d_safety(crane, slew_min=-0.2, slew_max=0.2, ramp_s=0.01)
    assert safety.slew_rate == crane.limits.slew_rate == 0.1
    h, s = 0.01, np.zeros(SENSORS_3D.size)
    s[CRANE3D.encoder("luff")] = 0.6  # within the luff range: the slew's range is tested
    x = start_state(0.0)
    refs = []
    for k in range(300):
        t = k * h
        x = supervise(x, t, h, (0.5 * t, 0.5, 0.0), (x[S_REF], 0.0), (t, 1.0), s, (0.0, 0.0),
                      safety, axis="slew", channel=SENSORS_3D)  # fmt: skip
        refs.append(x[S_REF])
    assert np.max(np.diff(refs)) <= 0.1 * h + 1e-12
    assert max(refs) == pytest.approx(0.2)
    bad = s.copy()
    bad[CRANE3D.encoder("slew")] = 0.3
    x = supervise(start_state(0.0), 0.0, h, (0.0, 0.0, 0.0), (0.3, 0.0), (0.0, 1.0), bad,
                  (0.0, 0.0), safety, axis="slew", channel=SENSORS_3D)  # fmt: skip
    assert x[S_MODE] == REFUSED
    assert "sensor sigma = 0.3 rad is outside its range [-0.2, 0.2] rad" in refusal_text(
        x, safety, SENSORS_3D
    )
    with pytest.raises(ParameterError, match="slew range"):
        crane3d_safety(crane, slew_min=0.5, slew_max=0.2)
    with pytest.raises(ParameterError, match="axis must be luff or slew"):
        safety.limits("hoist")


def test_what_the_3d_bus_does_not_carry_is_refused_by_name():
    with pytest.raises(ParameterError, match="operator slew and luff moves"):
        check_realtime_3d(SwingFeedback(LAW), OperatorCommands(slew=(Move(1.0, 10.0, 0.2),)))
    with pytest.raises(ParameterError, match="saturation_aware"):
        check_realtime_3d(SwingFeedback(LAW, saturation_aware=True), None)


def test_3d_hardware_in_the_loop_matches_the_one_diagram_and_holds_both_drives(tmp_path):
    """The T-ACS slewed 45 deg in the oblique resonant sea under both laws (k = 0.05, tau =
    2.5 s), the cargo released at theta = 0.05 rad and phi = 0.03 rad, the controller and the
    simulated crane at a quarter of real time over memq:// (sensors every 5 ms, commands every
    10 ms), the sensors silent from 2.0 s to 2.3 s. Before the silence the swing in and out
    of the plane follows the one diagram within 0.5 % of its peak (measured on an idle
    machine: 0.013 % in the plane, 0.12 % out of it, with the loop's latency one command
    period, 10 ms), and the slew and luff within 1e-4 rad (measured 3e-5). In the silence
    both supervisors hold (within the watchdog and a few periods) and both drives brake; the
    log replays as the 3-D set. (At half the periods the differences halved on an idle
    machine, 0.48 and 0.55 of them; with the suite's other worker on the second core they
    did not always: at 1e-6 rad the threads' meeting times decide. The planar test,
    ``tests/test_realtime.py``, holds the proportion.)"""
    crane = params.tacs1_3d(slew_angle=math.radians(45.0))
    motion, law = _oblique(crane), SwingFeedback(LAW, LAW)
    horizon, quiet, start = 3.0, (2.0, 2.3), dict(theta0=0.05, phi0=0.03)
    ref = build_crane3d_diagram(crane, motion, law, log_period=0.0025).simulate(horizon, **start)
    before = ref.t < quiet[0]

    def differences(hil):
        out = {}
        for name in ("theta", "phi", "beta", "sigma"):
            mine = np.interp(ref.t[before], hil.t, getattr(hil, name))
            out[name] = np.max(np.abs(mine - ref[name][before]))
        return out

    log = MessageLog(CRANE3D)
    hil = run_hil3d(crane, motion, law, horizon, realtime_rate=0.25, command_period=0.01,
                    silent=[quiet], log=log, **start)  # fmt: skip
    diff = differences(hil)
    assert diff["theta"] < 0.005 * 0.05 and diff["phi"] < 0.005 * 0.03
    assert diff["beta"] < 1e-4 and diff["sigma"] < 1e-4
    assert np.median(hil.latency) <= 0.01 + 0.005 + 1e-9
    t = hil.status_t
    for status in (hil.status, hil.slew_status):
        modes = status[0].astype(int)
        assert np.all(modes[(t > 0.0) & (t < quiet[0])] == AUTO)
        assert np.all(modes[(t > quiet[0] + 0.1) & (t < quiet[1])] == HOLD)
    after = hil.hold_after(quiet[0])
    assert after <= crane3d_safety(crane).watchdog_s + 4 * 0.01
    rec = replay(log.save(tmp_path / "log3d.npz"))
    held = (rec.t > quiet[1] + 0.05) & (rec.t < horizon - 0.1)
    assert np.all(rec["slew_hold"][held] == 1.0) and np.all(rec["luff_hold"][held] == 1.0)
    assert np.all(rec["slew_hold"][rec.t < quiet[0] - 0.05] == 0.0)
    assert np.max(np.abs(rec["phi"] - np.interp(rec.t, hil.t, hil.phi))) < 1e-9


def test_a_3d_scenario_runs_over_the_bus_and_refuses_operator_moves(tmp_path):
    """A ``crane3d`` scenario with a ``realtime`` section: its safety layer takes the 3-D
    crane's slew limits and its command period the finer law's; with the operator slewing it
    is refused by the key; a planar scenario refuses the slew keys."""
    text = """
name: rt3d
crane: {preset: tacs1}
sea:
  roll:  {amplitude_deg: 1.0, frequency_hz: 0.0957}
controller: {type: delayed_feedback, gain: 0.05, delay_s: 2.5, sample_period_s: 0.02}
slew_deg: 45
crane3d:
  slew_controller: {gain: 0.05, delay_s: 2.5}
  operator:
    hoist: [{start_s: 1, duration_s: 30, cable_length_m: 13.716}]
horizon_s: 5
realtime: {slew_torque_Nm: 1.0e6}
"""
    path = tmp_path / "rt3d.yaml"
    path.write_text(text)
    scenario = load_scenario(path)
    rt = scenario.realtime
    assert rt.safety.slew_rate == scenario.crane3d.limits.slew_rate
    assert rt.safety.slew_torque == 1.0e6
    assert rt.command_period == 0.02
    moved = text.replace("    hoist:", "    slew: [{start_s: 1, duration_s: 30, slew_deg: 90}]\n"
                         "    hoist:")  # fmt: skip
    path.write_text(moved)
    with pytest.raises(ScenarioError, match="crane3d.operator.slew: not with realtime"):
        load_scenario(path)
    path.write_text(text + "sensors: {mru: {}}\n")
    with pytest.raises(ScenarioError, match="sensors.mru: not with realtime"):
        load_scenario(path)
    planar = text.split("slew_deg: 45")[0] + "horizon_s: 5\nrealtime: {slew_rate_rad_s: 0.1}\n"
    path.write_text(planar)
    with pytest.raises(ScenarioError, match="realtime.slew_rate_rad_s"):
        load_scenario(path)


def test_the_3d_controller_and_crane_as_two_programs_take_both_drives_without_a_kick():
    """``scenarios/tacs_3d_realtime_hil.yaml`` started apart, as on a crane, the cargo
    released at 3 deg: the 3-D controller waits for the sensors, checks them and takes both
    drives from their brakes without a kick (the luff torque every 5 ms within 1 % of its
    holding torque over the first second, each feed-forward seated on the torque its drive
    reports; the slew's below), then drives both on the laws; the simulated
    crane's record has the 3-D signals. Each program loads its compiled kernels before its
    clock starts (``warm_up``): loaded on the first tick, the crane's stalled and the
    controller's watchdog held both drives 0.1 s in."""
    example = Path(__file__).resolve().parents[1] / "scenarios" / "tacs_3d_realtime_hil.yaml"
    base = yaml.safe_load(example.read_text())
    scenario = parse_scenario(with_changes(base, initial_cable_angle_deg=3.0, horizon_s=4))
    run, rec = _two_programs(scenario, 4.0, rate=0.5)
    modes = run.modes()
    assert modes[0] == "waiting" and modes[-1] == "auto" and "hold" not in modes
    luff = rec["luff_torque"]
    assert np.max(np.abs(np.diff(luff[rec.t < 1.0]))) < 0.01 * abs(luff[0])
    # the slew holds no weight on the level ship (its holding torque 0): its torque rises
    # from 0 smoothly as the laws take the swing, by at most 2 % of its drive's limit in a
    # sensor period (measured 1.3 %; the rise's own slope, no step at the hand-over)
    slew = rec["slew_torque"]
    step = np.max(np.abs(np.diff(slew[rec.t < 1.0])))
    assert step < 0.02 * scenario.crane3d.limits.slew_torque
    assert {"phi", "sigma", "slew_torque"} <= set(rec.signals)
    assert np.ptp(rec.beta[rec.t > 2.0]) > 1e-3  # on the law, blended in over a period


def test_the_3d_operator_panel_takes_both_drives_and_gives_them_back(tmp_path):
    """Over memq:// the 3-D panel (``OPERATOR_3D``) takes both drives at 0.2 s to 0.01 rad of
    slew and 0.005 rad of luff from their start angles, and gives them back at 2.6 s, with
    2 s blends: both supervisors follow the operator (the slew and the luff within 2e-3 rad
    of the panel's angles by 2.5 s; measured 1e-4 and 4e-4), no limit acts, the luff torque
    does not step at either hand-over (its largest change per 5 ms over the whole run was
    1.0 % and 2.8 % of its holding torque in two runs; with 1 s blends the blend reached the
    luff's rate limit, 55 ticks, and kicked it by 10 MN m, the limits' documented step), and
    the log says when the operator had them."""
    crane = params.tacs1_3d(slew_angle=math.radians(45.0))
    motion, law = _oblique(crane), SwingFeedback(LAW, LAW)
    sigma_op, beta_op = crane.slew_angle + 0.01, crane.crane.boom.luff_angle + 0.005
    log = MessageLog(CRANE3D)
    hil = run_hil3d(crane, motion, law, 3.2, realtime_rate=0.5, command_period=0.01,
                    safety=crane3d_safety(crane, ramp_s=2.0), log=log,
                    panel=[(0.2, 1.0, sigma_op, beta_op), (2.6, 0.0, 0.0, 0.0)])  # fmt: skip
    t = hil.status_t
    for status in (hil.status, hil.slew_status):
        modes = status[0].astype(int)
        assert np.all(modes[(t > 0.4) & (t < 2.6)] == OPERATOR)
        assert np.all(modes[t > 2.8] == AUTO)
        assert status[4][-1] == 0  # no limit acted
    assert abs(np.interp(2.5, hil.t, hil.sigma) - sigma_op) < 2e-3
    assert abs(np.interp(2.5, hil.t, hil.beta) - beta_op) < 2e-3
    # no step at either hand-over: the luff torque's largest change just after each is at
    # most 3 times the median change around it, as the planar panel's test (the changes of
    # each command: the 5 ms record repeats a 10 ms command's torque; measured 0.39 and 0.77;
    # with 1 s blends 49.6 at the take-over)
    luff = hil.torques["luff"]
    change, tc = np.abs(np.diff(luff)), hil.t[1:]
    for switch in (0.2, 2.6):
        near = (tc > switch) & (tc < switch + 0.05)
        around = (tc > switch - 0.2) & (tc < switch + 0.5) & (change > 0)
        assert np.max(change[near]) <= 3.0 * np.median(change[around])
    rec = replay(log.save(tmp_path / "panel.npz"))
    assert np.all(rec["manual"][(rec.t > 0.4) & (rec.t < 2.55)] == 1.0)
    assert np.all(rec["manual"][rec.t > 2.8] == 0.0)
