"""The scale-model experiment: sensors, platform deck motion, the experiment diagram."""

import numpy as np
import pytest
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource
from scipy.signal import lsim

from cranedrake import params
from cranedrake.builders import EXPERIMENT_CONFIG, build_scale_experiment, simulator_config
from cranedrake.calibration.experiment import CALIBRATED
from cranedrake.files.scenario import ScenarioError, parse_scenario
from cranedrake.physics.carpal_wrist import inverse_kinematics
from cranedrake.physics.kinematics import (
    boom_clearance,
    boom_line_side,
    cargo_position,
    pivot_motion,
    tip_motion,
)
from cranedrake.physics.rotation import rotation_matrix
from cranedrake.systems import holding_torque, platform_pose
from cranedrake.systems.platform_deck import PlatformDeckMotion
from cranedrake.systems.sensors import BoomMotorFriction, Encoder, SampledTiltSensor

CRANE = params.scale_model()
WRIST = params.PLATFORM_WRIST


def test_tilt_sensor_samples_at_20_per_second_and_differences():
    builder = DiagramBuilder()
    src = builder.AddSystem(ConstantVectorSource(np.zeros(3)))
    tilt = builder.AddSystem(SampledTiltSensor(0.05))
    builder.Connect(src.get_output_port(), tilt.roll_input)
    diagram = builder.Build()
    ctx = diagram.CreateDefaultContext()
    src_ctx = src.GetMyMutableContextFromRoot(ctx)
    src.get_mutable_source_value(src_ctx).SetFromVector([0.01, 0, 0])
    sim = Simulator(diagram, ctx)
    sim.AdvanceTo(0.051)  # samples at 0 and 0.05
    out = tilt.measured_roll_output.Eval(tilt.GetMyContextFromRoot(sim.get_context()))
    np.testing.assert_allclose(out, [0.01, 0.0, 0.0])
    # it counts its readings (the cable-angle observer corrects with a new one)
    assert tilt.readings_output.Eval(tilt.GetMyContextFromRoot(sim.get_context()))[0] == 2.0
    assert tilt.ToAutoDiffXd() is not None
    with pytest.raises(ValueError, match="sample_period"):
        SampledTiltSensor(0.0)


def test_encoder_quantizes_and_friction_opposes_motion():
    enc = Encoder(0.01, 0.005)
    assert enc.quantize(0.0149) == pytest.approx(0.01)
    assert enc.quantize(-0.016) == pytest.approx(-0.02)
    assert enc.ToAutoDiffXd() is not None
    with pytest.raises(ValueError, match="resolution"):
        Encoder(0.0, 0.005)
    fr = BoomMotorFriction(2.0)
    ctx = fr.CreateDefaultContext()
    fr.drive_torque_input.FixValue(ctx, [10.0])
    fr.boom_rate_input.FixValue(ctx, [1.0])
    assert fr.boom_torque_output.Eval(ctx)[0] == pytest.approx(8.0)
    fr.boom_rate_input.FixValue(ctx, [-1.0])
    assert fr.boom_torque_output.Eval(ctx)[0] == pytest.approx(12.0)
    assert fr.ToAutoDiffXd() is not None


def test_deck_motion_puts_the_pivot_where_the_platform_does():
    """The equivalent (roll, heave, sway) reproduce the deck-fixed pivot's position; their
    rates match finite differences of the pose along a leg trajectory."""
    deck = PlatformDeckMotion(WRIST, CRANE.boom)
    R = rotation_matrix(np.radians(1.5), 0.0, 0.0)
    plunge, d3, _ = platform_pose(0.01, R, WRIST, (0.0, 0.0))
    legs = inverse_kinematics(d3, plunge, WRIST)
    alpha, heave, sway = deck.planar_pose(legs)
    assert alpha == pytest.approx(np.radians(1.5), rel=1e-9)
    b = CRANE.boom
    x, y = pivot_motion(
        (alpha, 0, 0), (heave, 0, 0), b.pivot_distance, b.pivot_angle, (sway, 0, 0)
    )[0:2]
    # Rigid rotation by alpha about G plus the heave, with the wrist's parasitic sway.
    assert y == pytest.approx(b.pivot_distance * np.sin(b.pivot_angle + alpha) + heave)
    assert abs(sway) < 1e-3 and abs(heave - 0.01) < 1e-3
    # Rates: along a(t) = a0 + v t, compare with a finite difference of the pose.
    v = np.array([0.02, -0.01, 0.015])
    motion = deck.deck_motion(np.concatenate([legs, v, np.zeros(3)]))
    h = 1e-6
    fd = (deck.planar_pose(legs + v * h) - deck.planar_pose(legs - v * h)) / (2 * h)
    np.testing.assert_allclose(motion[[1, 4, 7]], fd, rtol=1e-5, atol=1e-10)


def test_experiment_at_rest_stays_at_rest():
    handles = build_scale_experiment(
        CRANE, params.ShipMotion(), params.SCALE_CONTROL, params.Sensors.ideal()
    )
    run = handles.simulate(2.0)
    assert np.max(np.abs(run.theta)) < 1e-9
    assert np.max(np.abs(run.beta - CRANE.boom.luff_angle)) < 1e-9


def test_rk2_matches_rk3_with_ideal_sensors():
    motion = params.scale_model_resonant_motion()
    h = build_scale_experiment(CRANE, motion, params.SCALE_CONTROL, params.Sensors.ideal())
    rk2 = h.simulate(2.0)  # the default: fixed-step RK2 at 1 ms
    rk3 = h.simulate(2.0, config=simulator_config("runge_kutta3", 1e-3, 1e-7))
    n = min(rk2.t.size, rk3.t.size)
    assert np.max(np.abs(rk2.theta[:n] - rk3.theta[:n])) < 0.02 * np.max(np.abs(rk3.theta))


def test_a_swing_into_the_boom_stops_the_run_and_says_when():
    """A 60 deg boom, the cargo released 0.6 rad outboard: it swings back inboard and meets
    the boom line (at theta = -(90 - 60) deg less the clearance) within half a period."""
    steep = params.scale_model(luff_angle=np.radians(60))
    handles = build_scale_experiment(steep, params.ShipMotion(), None, params.Sensors.ideal())
    run = handles.simulate(5.0, theta0=0.6)
    half_period = steep.cargo.period / 2
    assert run.strike_time is not None and 0.5 * half_period < run.strike_time < half_period
    assert run.t[-1] <= run.strike_time + 0.01
    assert run.theta[-1] < -0.3


def test_sensor_and_servo_parameters_are_validated():
    with pytest.raises(ValueError, match="tilt_sample_rate"):
        params.Sensors(tilt_sample_rate=0.0)
    with pytest.raises(ValueError, match="friction"):
        params.Sensors(friction=-1.0)
    with pytest.raises(ValueError, match="torque_per_volt"):
        params.BoomServo(torque_per_volt=0.0)
    with pytest.raises(ValueError, match="control_period"):
        build_scale_experiment(
            CRANE, params.ShipMotion(), params.DelayedFeedback(0.5, 0.55, 0.011), params.Sensors()
        )


def test_backlash_follows_only_past_the_gap():
    from pydrake.systems.primitives import ConstantVectorSource

    from cranedrake.systems.sensors import Backlash

    builder = DiagramBuilder()
    src = builder.AddSystem(ConstantVectorSource(np.zeros(1)))
    lash = builder.AddSystem(Backlash(0.1, 0.001))
    builder.Connect(src.get_output_port(), lash.u_input)
    diagram = builder.Build()
    ctx = diagram.CreateDefaultContext()
    src_ctx = src.GetMyMutableContextFromRoot(ctx)
    sim = Simulator(diagram, ctx)
    for x, expected in ((0.04, 0.0), (0.2, 0.15), (0.17, 0.15), (0.0, 0.05)):
        src.get_mutable_source_value(src_ctx).SetFromVector([x])
        sim.AdvanceTo(sim.get_context().get_time() + 0.0015)
        y = lash.y_output.Eval(lash.GetMyContextFromRoot(sim.get_context()))[0]
        assert y == pytest.approx(expected), x
    assert lash.ToAutoDiffXd() is not None


def test_platform_with_encoders_and_backlash():
    """At rest the legs stay home; under the Fig 4.9 motion the backlash adds at most its
    half-width to the tracking error (the encoders' 0.0009 deg at the leg hardly matter)."""
    from dataclasses import replace

    from cranedrake.builders import build_platform_diagram
    from cranedrake.figures.fig4_9 import MOTION

    drive = replace(
        params.PLATFORM_DRIVE,
        encoder_resolution=params.PLATFORM_ENCODER,
        backlash=params.PLATFORM_BACKLASH,
    )
    rest = build_platform_diagram(params.ShipMotion(), drive=drive).simulate(0.3)
    np.testing.assert_allclose(rest["actual_legs"], np.arcsin(0.875), atol=1e-12)
    ideal = build_platform_diagram(MOTION).simulate(2.0)
    real = build_platform_diagram(MOTION, drive=drive).simulate(2.0)
    e_ideal = np.max(np.abs(ideal["actual_legs"] - ideal["desired_legs"]))
    e_real = np.max(np.abs(real["actual_legs"] - real["desired_legs"]))
    assert e_real <= e_ideal + params.PLATFORM_BACKLASH / 2 + 1e-3
    assert e_real != e_ideal


def test_strike_prefilter_is_a_lower_bound_of_the_clearance():
    """The strike monitor skips the clearance computation while l cos(theta - gamma) (the
    cargo's distance below the boom's line) exceeds the clearance: that must never exceed
    the true distance to the boom segment."""
    rng = np.random.default_rng(5)
    b, l = CRANE.boom, CRANE.cargo.cable_length
    for _ in range(200):
        roll = (rng.uniform(-0.05, 0.05), 0.0, 0.0)
        heave = (rng.uniform(-0.02, 0.02), 0.0, 0.0)
        beta, theta = rng.uniform(0.3, 1.3), rng.uniform(-1.5, 1.5)
        pivot = pivot_motion(roll, heave, b.pivot_distance, b.pivot_angle)
        tip = tip_motion(roll, heave, (beta, 0, 0), b.pivot_distance, b.pivot_angle, b.length)
        cargo = cargo_position(tip[0], tip[1], theta, l)
        gap = boom_clearance(cargo[0], cargo[1], pivot[0], pivot[1], tip[0], tip[1])
        assert gap >= l * abs(boom_line_side(theta, roll[0] + beta)) - 1e-12


def _experiment_run(sensors, horizon=5.0):
    crane = params.scale_model()
    motion = params.scale_model_resonant_motion()
    return build_scale_experiment(crane, motion, params.SCALE_CONTROL, sensors).simulate(horizon)


def test_the_tilt_sensor_s_lag_is_a_first_order_filter():
    """The measured roll (ideal sampling) is the deck's roll through tau y' + y = u, checked
    against SciPy's integration of the same filter on the logged deck roll."""
    tau = 0.1
    run = _experiment_run(
        params.Sensors(tilt_sample_rate=None, encoder_resolution=None, friction=0.0, tilt_lag=tau)
    )
    _, filtered, _ = lsim(([1.0], [tau, 1.0]), run.roll, run.t)
    late = run.t > 1.0
    assert np.max(np.abs(run.measured_roll[late] - filtered[late])) < 2e-3 * np.max(
        np.abs(run.roll)
    )


def test_the_tilt_sensor_s_noise_is_seeded_and_of_its_size():
    base = dict(tilt_sample_rate=None, encoder_resolution=None, friction=0.0, tilt_noise=1e-3)
    a = _experiment_run(params.Sensors(noise_seed=1, **base), 2.0)
    b = _experiment_run(params.Sensors(noise_seed=1, **base), 2.0)
    c = _experiment_run(params.Sensors(noise_seed=2, **base), 2.0)
    assert np.array_equal(a.measured_roll, b.measured_roll)
    assert not np.array_equal(a.measured_roll, c.measured_roll)
    assert np.std(a.measured_roll - a.roll) == pytest.approx(1e-3, rel=0.15)


def test_a_boom_held_by_stiction_does_not_move():
    """Stick-slip friction whose breakaway no servo torque reaches holds the boom where it
    started; at the breakaway of the sliding level it moves as with the smoothed friction."""
    stuck = _experiment_run(params.Sensors(friction=2.0, breakaway=1e4), 3.0)
    assert np.ptp(stuck.beta) < 1e-6
    slipping = _experiment_run(params.Sensors(friction=2.0, breakaway=2.0), 3.0)
    assert np.ptp(slipping.beta) > 1e-3
    with pytest.raises(ValueError, match="breakaway must be >= the sliding friction"):
        params.Sensors(friction=2.0, breakaway=1.0)


def test_a_scenario_file_sets_the_sensor_model():
    data = {
        "name": "x",
        "crane": {"preset": "scale_model"},
        "sea": {"resonant": {}},
        "controller": {
            "type": "delayed_feedback",
            "gain": 0.5,
            "delay_s": 0.55,
            "sample_period_s": 0.005,
        },
        "platform": True,
        "horizon_s": 5,
        "sensors": {
            "tilt_lag_s": 0.05,
            "tilt_noise_deg": 0.05,
            "breakaway_Nm": 3.0,
            "noise_seed": 4,
        },
    }
    s = parse_scenario(data).sensors
    assert (s.tilt_lag, s.breakaway, s.noise_seed) == (0.05, 3.0, 4)
    assert s.tilt_noise == pytest.approx(np.radians(0.05))
    with pytest.raises(ScenarioError, match="sensors.breakaway_Nm = 1.0: breakaway must be"):
        parse_scenario(dict(data, sensors={"breakaway_Nm": 1.0}))
    with pytest.raises(ScenarioError, match="sensors.tilt_lag_s = -1.0: tilt_lag must be"):
        parse_scenario(dict(data, sensors={"tilt_lag_s": -1.0}))


def test_the_servo_model_holds_a_still_boom_and_follows_the_law():
    """The full servo (held command, 50 Hz torque lag, pull-only cable with a peak torque,
    the rotor's inertia, stick-slip) starts at the holding torque, so a still platform stays
    exactly still on exact sensors (quantized encoders make any such loop jitter by about a
    quantum); on Fig 6.6's sea with the realistic sensors it still controls the swing."""
    crane = params.scale_model()
    servo = params.BoomServo(
        bandwidth_hz=50.0, max_torque=60.0, pull_only=True, reflected_inertia=0.064
    )
    exact = params.Sensors(
        tilt_sample_rate=None, encoder_resolution=None, command_hold=True, breakaway=3.0
    )
    assert holding_torque(crane.boom.luff_angle, 0.0, crane) > 0  # the cable is taut
    still = build_scale_experiment(
        crane, params.ShipMotion(), params.SCALE_CONTROL, exact, servo
    ).simulate(2.0)
    assert np.ptp(still.beta) < 1e-9 and np.max(np.abs(still.theta)) < 1e-9
    sensors = params.Sensors(command_hold=True, breakaway=3.0)
    run = build_scale_experiment(
        crane, params.scale_model_resonant_motion(), params.SCALE_CONTROL, sensors, servo
    ).simulate(10.0)
    assert 1e-3 < np.max(np.abs(run.theta)) < 0.1
    with pytest.raises(ValueError, match="bandwidth_hz must be in"):
        params.BoomServo(bandwidth_hz=0.0)
    with pytest.raises(ValueError, match="reflected_inertia must be >= 0"):
        params.BoomServo(reflected_inertia=-1.0)


def test_the_computed_torque_drive_on_the_experiment_s_sensors():
    """Eq 5.15 on what the computer measures (the encoders, the tilt sensor; no heave or sway
    sensor) holds a still boom on exact sensors, and controls Fig 6.6's swing on the
    realistic ones."""
    crane = params.scale_model()
    exact = params.Sensors(tilt_sample_rate=None, encoder_resolution=None, friction=0.0)
    still = build_scale_experiment(
        crane, params.ShipMotion(), params.SCALE_CONTROL, exact, drive="computed_torque"
    ).simulate(1.0)
    assert np.ptp(still.beta) < 1e-9
    run = build_scale_experiment(
        crane,
        params.scale_model_resonant_motion(),
        params.SCALE_CONTROL,
        params.Sensors(),
        drive="computed_torque",
    ).simulate(5.0)
    assert 1e-4 < np.max(np.abs(run.theta)) < 0.1
    with pytest.raises(ValueError, match="drive must be pid or computed_torque"):
        build_scale_experiment(
            crane, params.ShipMotion(), params.SCALE_CONTROL, exact, drive="magic"
        )


def test_the_computer_s_pid_is_discrete_at_its_loop():
    """With the computer's held command, everything the PID reads (the law's reference from
    the delay line and the sampled tilt sensor, the encoders) is held between loops, so its
    integral advances by exactly T e_k each loop of T = 5 ms, and its command is computed and
    held once a loop: the continuous integrator is the computer's discrete sum (a forward
    rectangle), to round-off."""
    handles = build_scale_experiment(
        CALIBRATED.crane(),
        params.scale_model_resonant_motion(),
        params.SCALE_CONTROL,
        CALIBRATED.sensors(),
        CALIBRATED.servo(),
    )
    sim = Simulator(handles.diagram, handles.initial_context())
    ApplySimulatorConfig(EXPERIMENT_CONFIG, sim)
    sim.Initialize()
    pid, T = handles.pid, handles.sensors.control_period
    pid_context = pid.GetMyContextFromRoot(sim.get_context())

    def integral():
        return pid_context.get_continuous_state_vector().GetAtIndex(0)

    def error():
        desired = pid.get_input_port_desired_state().Eval(pid_context)
        measured = pid.get_input_port_estimated_state().Eval(pid_context)
        return desired[0] - measured[0]

    steps = []
    for k in range(1, 41):  # 0.2 s: the reference moves with the law and the noisy tilt
        z0 = integral()
        sim.AdvanceTo(k * T - 4e-3)  # inside the loop: this loop's held error
        e, z_mid = error(), integral()
        sim.AdvanceTo(k * T - 2e-3)
        assert error() == e  # held within the loop
        sim.AdvanceTo(k * T)
        steps.append((integral() - z0, T * e, z_mid - z0))
    change, expected, partial = np.array(steps).T
    assert np.ptp(expected) > 0  # the error changes from loop to loop
    np.testing.assert_allclose(change, expected, rtol=0, atol=1e-17)
    np.testing.assert_allclose(partial, expected / 5, rtol=0, atol=1e-17)
