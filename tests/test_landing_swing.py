"""The in-plane swing law in the landing's loop (``physics.landing``: ``rope_angle``,
``luffed_tip``, ``luff_reference``, ``luff_servo_rate``; ``systems.LandingLuff``; the landing
lanes with the law): the luffed tip against the rigid boom of eq 5.12 computed another way,
the rope angle's rate against a finite difference, the drive's limit, the law cancelling the
ship's motion at the tip, the LeafSystem's AutoDiffXd conversion and its refusal of a target
out of reach, the lanes against the diagram, the law at zero gain and zero cancellation
against the held boom, the law damping the swing of the shipped landing, and the scenario's
keys."""

import math
from dataclasses import replace

import numpy as np
import pytest
from pydrake.autodiffutils import AutoDiffXd

from cranedrake.builders.landing import simulate_landing
from cranedrake.files.scenario import ScenarioError, load_scenario, parse_scenario
from cranedrake.files.yaml_strict import load_yaml_file
from cranedrake.lanes.landing import STEP, LandingLane, run_landing_lanes
from cranedrake.params import DelayedFeedback, ParameterError
from cranedrake.params.landing import LandingSwing, swing_numbers
from cranedrake.physics.kinematics import UnreachableTipTarget, tip_motion
from cranedrake.physics.landing import luff_reference, luff_servo_rate, luffed_tip, rope_angle
from cranedrake.systems.landing_luff import LandingLuff

SCENARIO = "scenarios/tacs_landing_ss3_swing_law.yaml"
LAW = DelayedFeedback(gain=0.3, delay=4.0, sample_period=0.01)
SWING = LandingSwing(LAW, boom_length=36.88, luff=math.radians(50.0))


def _numbers(swing=SWING, tip=(18.0, 40.0)):
    return swing_numbers(swing, *tip)


def test_the_luffed_tip_is_the_rigid_boom_of_eq_5_12():
    """The tip as the ship carries it at beta_0, moved by a luff to beta at beta', is
    ``kinematics.tip_motion`` of the boom at beta on the same rolling, heaving ship (the pivot
    at the numbers' d, phi): place and velocity, to round-off."""
    q = _numbers()
    roll, heave = (0.04, -0.02, 0.0), (0.3, 0.1, 0.0)
    held = tip_motion(roll, heave, (q.luff, 0.0, 0.0), q.d, q.phi, q.boom_length)
    beta, rate = q.luff + 0.07, -0.03
    moved = tip_motion(roll, heave, (beta, rate, 0.0), q.d, q.phi, q.boom_length)
    got = luffed_tip(held[:4], roll[:2], beta, rate, q)
    np.testing.assert_allclose(got, moved[:4], rtol=0, atol=1e-12)
    assert luffed_tip(held[:4], roll[:2], q.luff, 0.0, q) == tuple(held[:4])


def test_the_rope_angle_s_rate_is_its_derivative():
    def state(t):
        return (1.0 + 0.3 * t, -20.0 + 0.1 * t * t, 0.3, 0.2 * t, 0.5 * t, 30.0, 0.5, 0.0)

    x = state(2.0)
    theta, rate = rope_angle(*x[:4], *x[4:])
    h = 1e-6
    fd = (rope_angle(*state(2.0 + h)[:4], *state(2.0 + h)[4:])[0]
          - rope_angle(*state(2.0 - h)[:4], *state(2.0 - h)[4:])[0]) / (2 * h)  # fmt: skip
    assert theta == pytest.approx(math.atan2(x[0] - x[4], x[5] - x[1]))
    assert rate == pytest.approx(fd, rel=1e-7)


def test_the_drive_follows_within_its_rate_and_is_still_when_off():
    q = _numbers()
    assert luff_servo_rate(0.8, 0.81, 0.001, q) == pytest.approx(0.001 + q.servo_gain * 0.01)
    assert luff_servo_rate(0.8, 1.2, 0.0, q) == q.luff_rate
    assert luff_servo_rate(0.8, 0.2, -0.3, q) == -q.luff_rate
    assert luff_servo_rate(0.8, 1.2, 0.5, swing_numbers(None, 0.0, 0.0)) == 0.0


def test_the_law_puts_the_tip_at_eq_5_4_s_target_on_the_moving_ship():
    """With the ship's roll and sway cancelled in full (w = 1, the translation too), the
    reference's luff puts the tip of the rolling, swaying ship at x_0 + k L sin(theta(t -
    tau)) exactly, and its rate holds it there (the drive on its reference)."""
    q = _numbers(replace(SWING, feedback=replace(LAW, cancel_translation=True)))
    roll, sway, heave = (0.03, 0.01, 0.0), (0.4, -0.2, 0.0), (0.0, 0.0, 0.0)
    delayed, length = (0.05, 0.0), 38.0
    ref, ref_rate = luff_reference(delayed, roll[:2], sway[:2], length, q)
    tip = tip_motion(roll, heave, (ref, ref_rate, 0.0), q.d, q.phi, q.boom_length, sway)
    assert tip[0] == pytest.approx(q.x0 + q.gain * length * math.sin(delayed[0]), abs=1e-12)
    assert tip[2] == pytest.approx(0.0, abs=1e-12)


def _luff_context(system, delayed_theta=0.0):
    ctx = system.CreateDefaultContext()
    q = system.numbers
    system.ship_input.FixValue(ctx, [q.x0, 40.0, 0.1, 0.0, 0.01, 0.002, 0.0, 0.0])
    system.cargo_input.FixValue(ctx, [q.x0 + 1.0, 2.0, 0.2, 0.0, 38.0, 0.0])
    system.delayed_cable_input.FixValue(ctx, [delayed_theta, 0.01, 0.0])
    system.tension_input.FixValue(ctx, [2e5])
    system.set_luff(ctx, q.luff)
    return ctx


def test_the_luff_system_converts_to_autodiff_and_agrees():
    """``LandingLuff`` converts to AutoDiffXd (DESIGN.md section 4) and gives the float
    system's derivatives and outputs on the same inputs."""
    plain = LandingLuff(_numbers(), 0.01)
    ad = plain.ToAutoDiffXd()
    for system in (plain, ad):
        ctx = _luff_context(system)
        ctx.SetDiscreteState(system.EvalUniquePeriodicDiscreteUpdate(ctx))  # the gate too
        d = system.EvalTimeDerivatives(ctx).CopyToVector()
        tip = system.tip_output.Eval(ctx)
        if system is ad:
            assert isinstance(d[0], AutoDiffXd)
            d = np.array([v.value() for v in d])
            tip = np.array([v.value() for v in tip])
        else:
            want_d, want_tip = d, tip
    np.testing.assert_allclose(d, want_d, rtol=1e-15)
    np.testing.assert_allclose(tip, want_tip, rtol=1e-15)


def test_a_target_beyond_the_boom_s_reach_is_refused_by_name():
    """k 0.9, L 38 m and a delayed angle of 0.6 rad ask for the tip 19 m outboard of x_0: a
    36.9 m boom at 50 deg reaches 13 m farther."""
    system = LandingLuff(_numbers(replace(SWING, feedback=replace(LAW, gain=0.9))), 0.01)
    ctx = _luff_context(system, delayed_theta=0.6)
    with pytest.raises(UnreachableTipTarget, match="beyond the boom's reach"):
        system.EvalTimeDerivatives(ctx)


def test_bad_swing_settings_are_refused_by_name():
    for kwargs, name in (
        ({"boom_length": -1.0}, "boom_length"),
        ({"luff": 1.7}, "luff"),
        ({"luff_rate": 0.0}, "luff_rate"),
        ({"servo_gain": math.inf}, "servo_gain"),
    ):
        with pytest.raises(ParameterError, match=name):
            replace(SWING, **kwargs)
    with pytest.raises(ParameterError, match="feedback"):
        LandingSwing(0.3, 36.88, 0.8)


@pytest.fixture(scope="module")
def setup():
    return load_scenario(SCENARIO).landing


def test_a_lane_with_the_law_is_the_diagram_stepped_alike(setup):
    """The routine with heave compensation and the law, 30 s of the shipped scene: the lane's
    record (the cargo, the tip, the luff, its rate and reference) is the diagram's at the
    same fixed RK3 step to round-off (measured: 8e-11 m)."""
    routine = replace(setup.routine, mode="routine_ahc")
    lane = LandingLane(replace(setup.sea, seed=1), setup.crane_table, setup.lighter_table,
                       setup.scene, setup.container, setup.hoist, routine, setup.swing)  # fmt: skip
    (m,), (rec,) = run_landing_lanes([lane], 30.0, keep=True)
    ref = simulate_landing(lane.sea, lane.crane, lane.lighter, 30.0, lane.scene, lane.container,
                           lane.hoist, routine, step=STEP, swing=setup.swing)  # fmt: skip
    np.testing.assert_allclose(rec.state, ref.state, rtol=0, atol=1e-8)
    np.testing.assert_allclose(rec.tip, ref.tip, rtol=0, atol=1e-8)
    np.testing.assert_allclose(rec.boom, ref.boom, rtol=0, atol=1e-9)
    assert np.array_equal(rec.phase, ref.phase)
    assert m["unreachable"] is False
    assert np.ptp(rec.boom[0]) > math.radians(1.0)  # the law moved the boom


def test_the_law_at_zero_gain_and_no_cancellation_is_the_held_boom(setup):
    """k = 0 and w = 0: the reference is the nominal luff (acos(cos beta_0) - beta_0, a
    round-off), so the landing is the held boom's."""
    idle = replace(setup.swing, feedback=DelayedFeedback(0.0, 4.0, 0.01, cancellation=0.0))
    lanes = [LandingLane(replace(setup.sea, seed=2), setup.crane_table, setup.lighter_table,
                         setup.scene, setup.container, setup.hoist, setup.routine, swing)
             for swing in (None, idle)]  # fmt: skip
    _, (held, law) = run_landing_lanes(lanes, 40.0, keep=True)
    np.testing.assert_allclose(law.state, held.state, rtol=0, atol=1e-9)
    assert np.max(np.abs(law.boom[0] - setup.swing.luff)) < 1e-12


def test_the_law_damps_the_swing_of_the_shipped_landing(setup):
    """Beam seas at the scenario's Hs 1 m, four seeds, each landing and lift-off: the largest
    swing on the way down and up with the law on the luff (k 0.3, tau 4 s, the roll cancelled)
    is under 40 % of the held boom's (measured: 20-35 %), the drive within its 0.05 rad/s,
    the tip's reach never exceeded."""
    lanes = [LandingLane(replace(setup.sea, seed=seed), setup.crane_table,
                         setup.lighter_table, setup.scene, setup.container, setup.hoist,
                         setup.routine, swing)
             for seed in range(4) for swing in (None, setup.swing)]  # fmt: skip
    metrics = run_landing_lanes(lanes, 200.0)
    for held, law in zip(metrics[::2], metrics[1::2], strict=True):
        for key in ("approach_swing_deg", "lift_swing_deg"):
            assert law[key] < 0.4 * held[key], key
        assert law["luff_rate_peak_rad_s"] <= setup.swing.luff_rate + 1e-12
        assert law["unreachable"] is False and law["lifted"]


def test_the_scenario_s_controller_drives_the_landing_s_luff(tmp_path):
    """A landing scenario's ``controller`` is the law on the crane's boom (its length and luff
    angle) with ``landing.luff_drive``; a bad drive key is refused by its name."""
    s = load_scenario(SCENARIO).landing
    assert s.swing.feedback == LAW
    assert s.swing.boom_length == pytest.approx(36.88, abs=0.01)
    assert s.swing.luff == pytest.approx(math.radians(50.0))
    data = load_yaml_file(SCENARIO)
    data["landing"]["luff_drive"] = {"rate_rad_s": -0.1}
    with pytest.raises(ScenarioError, match=r"landing\.luff_drive\.rate_rad_s"):
        parse_scenario(data, source=str(tmp_path / "bad.yaml"))
    del data["controller"]
    data["landing"].pop("luff_drive")
    assert parse_scenario(data).landing.swing is None


def test_a_delay_that_follows_the_rope_is_the_scheduled_delay_line_s(setup):
    """``scale_delay``: the lane's delay of round(N sqrt(L / L_h)) samples at each stage's
    paid-out length is the diagram's ``ScheduledDelayLine`` (measured: 1.3e-10 m over 60 s),
    and it does change the run (the rope pays out from 35 to 43 m)."""
    scaled = replace(setup.swing, scale_delay=True)
    lanes = [LandingLane(replace(setup.sea, seed=1), setup.crane_table, setup.lighter_table,
                         setup.scene, setup.container, setup.hoist, setup.routine, swing)
             for swing in (setup.swing, scaled)]  # fmt: skip
    _, (fixed, rec) = run_landing_lanes(lanes, 60.0, keep=True)
    ref = simulate_landing(lanes[1].sea, setup.crane_table, setup.lighter_table, 60.0,
                           setup.scene, setup.container, setup.hoist, setup.routine, step=STEP,
                           swing=scaled)  # fmt: skip
    np.testing.assert_allclose(rec.state, ref.state, rtol=0, atol=1e-8)
    np.testing.assert_allclose(rec.boom, ref.boom, rtol=0, atol=1e-9)
    assert np.max(np.abs(rec.boom[2] - fixed.boom[2])) > 1e-4  # another reference
    data = load_yaml_file(SCENARIO)
    data["landing"]["scale_delay_with_period"] = True
    assert parse_scenario(data).landing.swing.scale_delay is True


def test_the_feedback_waits_while_the_load_cell_reads_the_cargo_on_the_deck():
    """Below half the weight on the load cell (the cargo on the deck, the rope slack) the
    sampled gate closes: the reference is the cancelling one of k = 0; above it, the law's."""
    numbers = swing_numbers(SWING, 18.0, 40.0, 0.0, gate_tension=1e5)
    system = LandingLuff(numbers, 0.01)
    idle = LandingLuff(swing_numbers(replace(SWING, feedback=replace(LAW, gain=0.0)), 18.0,
                                     40.0), 0.01)  # fmt: skip
    want = {}
    for name, s in (("law", system), ("idle", idle)):
        ctx = _luff_context(s, delayed_theta=0.05)
        want[name] = s.boom_output.Eval(ctx)[2]
    assert abs(want["law"] - want["idle"]) > 1e-3
    for tension, expect in ((2e5, "law"), (5e4, "idle")):
        ctx = _luff_context(system, delayed_theta=0.05)
        system.tension_input.FixValue(ctx, [tension])
        update = system.EvalUniquePeriodicDiscreteUpdate(ctx)
        ctx.SetDiscreteState(update)
        assert system.boom_output.Eval(ctx)[2] == pytest.approx(want[expect], abs=1e-12)
