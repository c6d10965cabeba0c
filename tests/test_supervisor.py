"""The controller's safety layer (issue 29): the watchdog's hold and the ramp back, the bumpless
transfer between the operator and the law, the limits on the command, the refusal to start
on a sensor out of range; tick by tick on ``supervise``, as a LeafSystem, and in the loop over
memq:// with the crane's sensors going silent."""

import math

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from cranedrake import params
from cranedrake.params import ParameterError
from cranedrake.realtime.crane_loop import run_hil
from cranedrake.realtime.message_log import MessageLog, replay
from cranedrake.realtime.messages import SENSORS
from cranedrake.realtime.supervisor import (
    AUTO,
    HOLD,
    OPERATOR,
    REFUSED,
    S_LIMITED,
    S_MODE,
    S_REF,
    Safety,
    Supervisor,
    crane_safety,
    start_state,
    supervise,
)

H = 0.01  # the controller's period
CRANE = params.tacs1()


def _sensors(theta=0.0, beta=0.6):
    v = np.zeros(SENSORS.size)
    v[0], v[3] = theta, beta
    return v


def _run(
    safety,
    horizon,
    law,
    stamps,
    operator=lambda t: (0.0, 0.0),
    beta0=0.6,
    sensors=None,
    refill=0.0,
):
    """Tick ``supervise`` every H to ``horizon``: ``law(t)`` -> (beta, beta'), ``stamps(t)``
    the last sensor timestamp the controller has (None: none yet), the boom measured on the
    reference. Returns the times, the references and the states."""
    x = start_state(beta0)
    times, refs, states = [], [], []
    boom = (beta0, 0.0)
    for k in range(int(round(horizon / H)) + 1):
        t = k * H
        stamp = stamps(t)
        received = (0.0, 0.0) if stamp is None else (stamp, 1.0)
        b, bd = law(t)
        s = _sensors(beta=boom[0]) if sensors is None else sensors
        x = supervise(x, t, H, (b, bd, 0.0), boom, received, s, operator(t), safety, refill)
        boom = (x[S_REF], 0.0)
        times.append(t)
        refs.append(x[S_REF])
        states.append(x.copy())
    return np.array(times), np.array(refs), np.array(states)


def _law(t):
    return 0.6 + 0.01 * t, 0.01


def test_the_watchdog_holds_the_boom_and_ramps_back_when_the_sensors_return():
    """Sensors every 5 ms until 1 s, silent to 2 s: the hold comes at the first tick more than
    N = 4 sensor periods after the last new message (1.03 s), the boom held at its angle then
    (the law off: the reference still while the law moves on); from 2 s the reference blends
    back onto the law over ramp_s, neither it nor its rate stepping."""
    safety = crane_safety(CRANE, ramp_s=1.0)

    def stamps(t):
        if t < 1.0 + 1e-9 or t >= 2.0 - 1e-9:
            return math.floor(t / SENSORS.period + 1e-9) * SENSORS.period
        return 1.0

    t, ref, x = _run(safety, 4.0, _law, stamps)
    modes = x[:, S_MODE].astype(int)
    hold = t[np.argmax(modes == HOLD)]
    assert hold == pytest.approx(1.03)
    assert np.all(modes[(t > 0) & (t < hold - 1e-9)] == AUTO)
    held = (t >= hold) & (t < 2.0)
    assert np.ptp(ref[held]) < 1e-12  # the law moves on; the boom is held
    assert ref[held][0] == pytest.approx(_law(1.02)[0], abs=1e-12)  # where the boom was
    assert np.all(modes[t >= 2.0] == AUTO)
    law = np.array([_law(v)[0] for v in t])
    # no step: each tick within the law's motion and the blend's (w' <= 1.875 / ramp_s)
    gap = abs(_law(2.0 + safety.ramp_s)[0] - _law(1.02)[0])  # the law moves on meanwhile
    assert np.max(np.abs(np.diff(ref))) < (0.01 + 1.875 * gap / safety.ramp_s) * H * 1.01
    back = t >= 2.0 - 2 * H  # nor does its rate, on the way back (the hold stops it at once)
    assert np.max(np.abs(np.diff(np.diff(ref[back])))) < 0.1 * gap * H
    assert np.allclose(ref[t >= 3.0], law[t >= 3.0], atol=1e-12)  # back on the law
    assert abs(ref[t == 2.5][0] - law[t == 2.5][0]) > 1e-4  # still fading at 2.5 s


def test_after_a_hold_the_law_waits_for_its_delay_line_to_refill():
    """With the law's delay tau = 0.5 s: the sensors back at 2 s, the law is taken up at
    2.5 s (its delay line then holds no sample of the silence), not before."""
    safety = crane_safety(CRANE, ramp_s=1.0)

    def stamps(t):
        if t < 1.0 + 1e-9 or t >= 2.0 - 1e-9:
            return math.floor(t / SENSORS.period + 1e-9) * SENSORS.period
        return 1.0

    t, _, x = _run(safety, 4.0, _law, stamps, refill=0.5)
    modes = x[:, S_MODE].astype(int)
    assert np.all(modes[(t > 1.03) & (t < 2.5 - 1e-9)] == HOLD)
    assert np.all(modes[t >= 2.5 - 1e-9] == AUTO)


def test_operator_and_law_hand_over_without_a_step_and_within_the_rate_limit():
    """The operator takes the boom at 1 s (to 0.9 rad) and gives it back at 8 s: the
    reference moves off the law at once at no more than luff_rate, reaches the operator's
    angle, and returns to the law as smoothly; the limit's ticks are counted."""
    safety = crane_safety(CRANE, ramp_s=2.0)

    def operator(t):
        return (1.0, 0.9) if 1.0 <= t < 8.0 else (0.0, 0.0)

    t, ref, x = _run(safety, 16.0, _law, lambda t: t, operator)
    modes = x[:, S_MODE].astype(int)
    assert np.all(modes[(t >= 1.0) & (t < 8.0)] == OPERATOR)
    assert np.max(np.abs(np.diff(ref))) <= safety.luff_rate * H * (1 + 1e-9)
    assert ref[np.argmin(np.abs(t - 7.9))] == pytest.approx(0.9, abs=1e-9)
    law = np.array([_law(v)[0] for v in t])
    assert np.allclose(ref[t >= 15.0], law[t >= 15.0], atol=1e-12)
    assert x[-1, S_LIMITED] > 0


def test_the_reference_stays_within_the_luff_range():
    """A law that asks for 2 rad (beyond the boom's 85 deg stop): the reference stops at the
    stop, each tick there counted."""
    safety = crane_safety(CRANE, luff_rate=math.inf, ramp_s=0.1)
    t, ref, x = _run(safety, 1.0, lambda t: (2.0, 0.0), lambda t: t)
    assert np.all(ref <= safety.luff_max) and ref[-1] == safety.luff_max
    assert x[-1, S_LIMITED] >= 0.9 * len(t) - 10


@pytest.mark.parametrize("theta", [0.5, float("nan")])
def test_a_sensor_out_of_range_at_the_start_is_refused_by_name(theta):
    """The first message reads the cable at 0.5 rad (beyond 20 deg), or NaN: the supervisor
    refuses, holds the start angle whatever the law asks, and says which sensor, its value
    and its range."""
    safety = crane_safety(CRANE)
    builder = DiagramBuilder()
    guard = builder.AddSystem(Supervisor(safety, H, 0.6))
    sources = {
        "law_reference": [0.8, 0.0, 0.0],
        "boom": [0.6, 0.0],
        "received": [0.0, 1.0],
        "sensors": _sensors(theta=theta),
    }
    for name, value in sources.items():
        src = builder.AddSystem(ConstantVectorSource(np.asarray(value, dtype=float)))
        builder.Connect(src.get_output_port(), guard.GetInputPort(name))
    diagram = builder.Build()
    sim = Simulator(diagram)
    sim.AdvanceTo(1.0)
    ctx = guard.GetMyContextFromRoot(sim.get_context())
    assert guard.GetOutputPort("status").Eval(ctx)[0] == REFUSED
    assert guard.GetOutputPort("reference").Eval(ctx)[0] == 0.6
    text = guard.refusal(ctx)
    assert text.startswith(f"the controller refused to start: sensor theta = {theta:.6g} rad")
    assert "outside its range [-0.349066, 0.349066] rad" in text


def test_bad_safety_settings_are_refused_by_name():
    with pytest.raises(ParameterError, match="watchdog_periods must be an integer >= 1"):
        crane_safety(CRANE, watchdog_periods=0)
    with pytest.raises(ParameterError, match="luff range must be 0 < luff_min < luff_max"):
        Safety(1.0, 0.5)
    with pytest.raises(ParameterError, match="ranges must be sensor fields"):
        Safety(0.1, 1.0, ranges={"wind": (0.0, 1.0)})
    with pytest.raises(ParameterError, match="ramp_s must be > 0 s"):
        Safety(0.1, 1.0, ramp_s=0.0)


def test_in_the_loop_the_crane_s_silence_puts_the_boom_on_hold_and_the_log_replays(tmp_path):
    """Over memq:// at half real-time, the crane's sensors silent from 1 s to 1.5 s: the
    controller holds within the watchdog's N sensor periods plus the loop's latency (a
    command period and the messages' delivery), the drive holds the boom still on its brake,
    and the law is taken up again once its delay line holds no sample of the silence
    (tau = 2.5 s after the sensors return), the drive taking the command back from its brake
    without a kick; the message log replays into a record whose
    cable angle is the crane's at every sensor message, with the silence as a gap."""
    crane, law = params.tacs1(), params.TACS_CONTROL
    motion = params.tacs1_resonant_motion(crane)
    safety = crane_safety(crane)
    log = MessageLog()
    hil = run_hil(crane, motion, law, 5.0, realtime_rate=0.5, silent=[(1.0, 1.5)], log=log)
    after = hil.hold_after(1.0)
    assert safety.watchdog_s < after <= safety.watchdog_s + 4 * law.sample_period
    modes, t = hil.modes(), hil.status_t
    assert np.all(modes[(t > 0.0) & (t < 1.0)] == AUTO)
    assert np.all(modes[(t > 1.0 + after + 0.01) & (t < 1.5 + law.delay - 0.03)] == HOLD)
    assert np.all(modes[t > 1.5 + law.delay + 0.03] == AUTO)
    hold_t = (hil.t > 1.1) & (hil.t < 3.9)
    auto_t = (hil.t > 0.0) & (hil.t < 1.0)
    # braked: the boom stopped from its motion then and held (measured: 0.074 of the luff's
    # travel in the second before, 1.4e-3 rad, the brake's stopping distance)
    assert np.ptp(hil.beta[hold_t]) < 0.1 * np.ptp(hil.beta[auto_t])
    # the drive takes the command back from its brake at the torque it applied: seated on
    # its reported torque, the largest 5 ms change around the return is within 1.5 % of the
    # holding torque (measured 0.77 %: the brake's torque changes over the loop's latency;
    # seated on the PID's integral instead, 3.3 %)
    torque = hil.torques["luff"]
    change = np.abs(np.diff(torque))
    back = (hil.t[1:] > 1.5 + law.delay - 0.05) & (hil.t[1:] < 1.5 + law.delay + 0.1)
    assert np.any(modes[(t > 1.5 + law.delay - 0.05) & (t < 1.5 + law.delay + 0.1)] == AUTO)
    assert np.max(change[back]) < 0.015 * np.median(np.abs(torque))
    rec = replay(log.save(tmp_path / "log.npz"))
    stamps = rec.t
    assert not np.any((stamps > 1.0 + 1e-9) & (stamps < 1.5 - 1e-9))
    assert np.all(rec["hold"][(stamps > 1.2) & (stamps < 3.9)] == 1.0)
    theta = np.interp(stamps, hil.t, hil.theta)
    assert np.max(np.abs(rec["theta"] - theta)) < 1e-9
    assert np.nanmedian(rec["command_latency"]) < 2 * law.sample_period


def test_in_the_loop_the_operator_s_panel_takes_the_boom_and_gives_it_back(tmp_path):
    """Over memq:// the operator's panel (``OPERATOR`` messages) takes the boom at 0.5 s to
    0.005 rad above its angle and gives it back at 3 s, with 2 s blends: the controller
    follows it to the operator's angle (within 3e-3 rad by 2.9 s), goes back to the law, and
    the luff torque never steps (each 5 ms within 1 % of the holding torque; no limit acts);
    the replayed log says when the operator had it."""
    crane, law = params.tacs1(), params.TACS_CONTROL
    motion = params.tacs1_resonant_motion(crane)
    beta_op = crane.boom.luff_angle + 0.005
    log = MessageLog()
    hil = run_hil(crane, motion, law, 4.0, realtime_rate=0.5, log=log,
                  safety=crane_safety(crane, ramp_s=2.0),
                  operator=[(0.5, 1.0, beta_op), (3.0, 0.0, 0.0)])  # fmt: skip
    modes, t = hil.modes(), hil.status_t
    assert np.all(modes[(t > 0.7) & (t < 3.0)] == OPERATOR)
    assert np.all(modes[t > 3.2] == AUTO)
    # at the operator's angle but for the PID's tracking with the cargo swinging (1.4e-3
    # rad measured), from the law's 0.0145 rad below it
    assert abs(np.interp(2.9, hil.t, hil.beta) - beta_op) < 3e-3
    assert hil.status[4][-1] == 0  # no limit acted
    rec = replay(log.save(tmp_path / "log.npz"))
    assert np.all(rec["manual"][(rec.t > 0.7) & (rec.t < 3.0)] == 1.0)
    assert np.all(rec["manual"][rec.t < 0.45] == 0.0) and np.all(rec["manual"][rec.t > 3.2] == 0.0)
    # each command's torque (one per command period) changes at the two hand-overs no more
    # than the boom's own motion makes it change around them: no step, no kink
    fresh = np.r_[True, np.diff(rec["luff_torque"]) != 0]
    t_c, torque = rec.t[fresh], rec["luff_torque"][fresh]
    change = np.abs(np.diff(torque))
    for switch in (0.5, 3.0):
        near = (t_c[1:] > switch) & (t_c[1:] < switch + 0.05)
        around = (t_c[1:] > switch - 0.5) & (t_c[1:] < switch + 0.5)
        assert np.max(change[near]) < 3.0 * np.median(change[around])


def test_the_rate_limit_counts_the_time_since_the_reference_it_counts_from():
    """The reference is read between the supervisor's ticks (the PID integrates through the
    period) and at a tick before its update: a law moving at 0.8 of the luff rate is never
    limited there. (The limit once counted one tick's motion from a reference two ticks old,
    clipped the rate to the limit's and gave the drive a 7 MN m kick, about one run in five.)"""
    from cranedrake.realtime.supervisor import reference

    safety = crane_safety(CRANE, ramp_s=0.2)  # the start's blend over by 1 s
    rate = 0.8 * safety.luff_rate

    def law(t):
        return 0.6 + rate * t, rate

    _, _, x = _run(safety, 1.0, law, lambda t: t)
    last = x[-1]  # after the tick at 1.0 s
    for t in (1.0, 1.005, 1.01):  # at the tick, between ticks, the next tick before its update
        ref, ref_rate, limited = reference(last, t, H, (*law(t), 0.0), (0.0, 0.0), (0.6, 0.0),
                                           safety)  # fmt: skip
        assert not limited and ref == pytest.approx(law(t)[0]) and ref_rate == pytest.approx(rate)


def test_the_watchdog_counts_the_crane_s_own_sensor_period():
    """At 40 ms sensors the watchdog waits 4 of them (160 ms), not 4 of the message set's
    5 ms (a crane publishing slower than every 20 ms would be held between every two
    messages); a safety layer counting another period than the sensors' is refused by name."""
    slow = crane_safety(CRANE, sensor_period=0.04)
    assert slow.watchdog_s == pytest.approx(0.16)
    x = start_state(0.6)
    for k in range(40):  # 0.4 s, a message every 40 ms: never silent
        t = k * H
        stamp = 0.04 * math.floor(t / 0.04 + 1e-9)
        x = supervise(x, t, H, (0.6, 0.0, 0.0), (0.6, 0.0), (stamp, 1.0), _sensors(), (0.0, 0.0),
                      slow)  # fmt: skip
        assert x[S_MODE] == AUTO
    with pytest.raises(ParameterError, match="safety.sensor_period must be the sensors' period"):
        slow.check_sensor_period(0.005)
    with pytest.raises(ParameterError, match="sensor_period must be > 0 s"):
        crane_safety(CRANE, sensor_period=0.0)
