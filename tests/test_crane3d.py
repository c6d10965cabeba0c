"""The 3-D crane's law, operator, drives, diagram and linearization: the planar reduction, eq
5.14 as the special case, energy, AutoDiff, S-curves, saturation, strikes, bad input."""

import math

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from cranedrake import params
from cranedrake.builders import BoomDrive, build_crane_diagram
from cranedrake.builders.crane3d import OperatorCommands, build_crane3d_diagram
from cranedrake.builders.crane3d_parts import segment_distance
from cranedrake.builders.operator import (
    PEAK_ACCELERATION,
    PEAK_RATE,
    Move,
    profile_trajectory,
    s_curve,
)
from cranedrake.builders.parts import simulator_config
from cranedrake.params import ActuatorLimits, DelayedFeedback, ParameterError, SwingFeedback
from cranedrake.params.crane3d import slew_inertia, static_luff_moment
from cranedrake.physics import frames3d as f3
from cranedrake.physics import kinematics3d as k3
from cranedrake.physics.kinematics import (
    UnreachableTipTarget,
    boom_line_side,
    feedback_tip_target,
    luff_for_tip_x,
)
from cranedrake.seas.ship_motion import calm
from cranedrake.stability.crane3d import linearize_open_loop_3d, plane_coupling
from cranedrake.systems import (
    Crane3dPlant,
    SwingFeedbackLaw3d,
    crane3d_terms,
    effective_inertias,
    holding_torques_3d,
)
from cranedrake.units import deg

STILL = (0.0, 0.0, 0.0)
LAW = DelayedFeedback(0.05, 2.5, 0.05)


def test_luff_reference_is_eq_5_14_on_a_rolling_ship():
    c = params.tacs1()
    b = c.boom
    rng = np.random.default_rng(5)
    for _ in range(10):
        roll, sway, heave = (tuple(rng.uniform(-1, 1, 3) * s) for s in (0.05, 0.5, 1.0))
        cable = tuple(rng.uniform(-1, 1, 3) * 0.2)
        ship = f3.ship_frame(roll, STILL, STILL, STILL, sway, heave)
        kl = 0.3 * c.cargo.cable_length
        luff_c = (b.luff_angle, 0.0, 0.0)
        targets = k3.swing_targets(cable, STILL, luff_c, kl, 0.0, b.length)
        slew, luff, miss = k3.boom_reference_3d(
            ship,
            k3.swing_centre(ship, b.pivot_distance, b.pivot_angle),
            STILL,
            targets,
            (STILL, luff_c),
            (False, True),
            b.pivot_distance,
            b.pivot_angle,
            b.length,
        )
        ref = luff_for_tip_x(
            feedback_tip_target(cable, b.nominal_tip_x, kl),
            roll,
            b.pivot_distance,
            b.pivot_angle,
            b.length,
        )
        assert np.allclose(luff, ref, rtol=0, atol=1e-12)
        assert slew == STILL and miss < 1e-9


@pytest.mark.parametrize("free", [(True, True), (True, False), (False, True)])
def test_reference_rates_are_time_derivatives(free):
    """On a ship in six degrees of freedom, with the operator's heading and luff moving, the
    references' rates and accelerations are the time derivatives of their values."""
    c = params.tacs1()
    b = c.boom

    def trig(a, w, t, offset=0.0):
        return (offset + a * np.sin(w * t), a * w * np.cos(w * t), -a * w * w * np.sin(w * t))

    def reference(t):
        ship = f3.ship_frame(
            trig(0.03, 1.0, t),
            trig(0.02, 1.3, t),
            trig(0.01, 0.7, t),
            trig(0.2, 1.0, t),
            trig(0.3, 0.5, t),
            trig(0.5, 2.0, t),
        )
        heading, luff_c = trig(0.2, 0.3, t, 0.7), trig(0.1, 0.4, t, 0.6)
        targets = k3.swing_targets(
            trig(0.1, 0.6, t), trig(0.08, 0.6, t), luff_c, 1.3, 2.0, b.length
        )
        return k3.boom_reference_3d(
            ship,
            k3.swing_centre(ship, b.pivot_distance, b.pivot_angle),
            heading,
            targets,
            (heading, luff_c),
            free,
            b.pivot_distance,
            b.pivot_angle,
            b.length,
        )

    t, h = 1.3, 1e-4
    (s0, b0, miss), (sp, bp, _), (sm, bm, _) = reference(t), reference(t + h), reference(t - h)
    assert miss < 1e-9
    for now, plus, minus in ((s0, sp, sm), (b0, bp, bm)):
        assert (plus[0] - minus[0]) / (2 * h) == pytest.approx(now[1], abs=1e-7)
        assert (plus[1] - minus[1]) / (2 * h) == pytest.approx(now[2], abs=1e-7)


def test_planar_reduction_closed_loop():
    """Slew fixed, no out-of-plane excitation, constant l: the 3-D diagram under the luff law
    gives the planar diagram's theta(t) (both on the same fixed steps)."""
    c3 = params.tacs1_3d(limits=ActuatorLimits())
    motion = params.tacs1_resonant_motion(c3.crane)
    config = simulator_config("runge_kutta3", 0.01, None)
    run3 = build_crane3d_diagram(c3, motion, SwingFeedback(params.TACS_CONTROL)).simulate(
        40.0, config=config
    )
    run2 = build_crane_diagram(c3.crane, motion, params.TACS_CONTROL, BoomDrive.PID).simulate(
        40.0, config=config
    )
    assert np.max(np.abs(run3.theta)) > 1e-3
    assert np.max(np.abs(run3.theta - run2.theta)) < 1e-9
    assert np.max(np.abs(run3.beta - run2.beta)) < 1e-9
    assert np.max(np.abs(run3.phi)) == 0.0 and np.max(np.abs(run3.sigma)) == 0.0


def test_energy_conserved_free_crane_on_still_ship():
    """No drive torque, no drag, constant l, still ship: T + V of boom, house and cargo is
    conserved while the boom falls, slews and the cargo swings in both planes."""
    c = params.tacs1_3d()
    builder = DiagramBuilder()
    plant = builder.AddSystem(Crane3dPlant(c))
    for port in plant.ship_inputs:
        builder.Connect(
            builder.AddSystem(ConstantVectorSource(np.zeros(3))).get_output_port(), port
        )
    hoist = builder.AddSystem(ConstantVectorSource([c.cargo.cable_length, 0.0, 0.0]))
    builder.Connect(hoist.get_output_port(), plant.hoist_input)
    for port in (plant.slew_torque_input, plant.luff_torque_input):
        builder.Connect(builder.AddSystem(ConstantVectorSource([0.0])).get_output_port(), port)
    diagram = builder.Build()
    simulator = Simulator(diagram)
    context = plant.GetMyMutableContextFromRoot(simulator.get_mutable_context())
    plant.set_state(context, (0.3, 0.8, 0.2, -0.3), (0.1, 0.0, 0.0, 0.2))
    simulator.get_mutable_integrator().set_target_accuracy(1e-10)

    def energy():
        x = context.get_continuous_state_vector().CopyToVector()
        mass, _ = crane3d_terms(
            x[:4], x[4:], f3.level_ship(), STILL, (c.cargo.cable_length, 0.0, 0.0), c.numbers
        )
        kinetic = 0.5 * x[4:] @ np.array(mass, dtype=float) @ x[4:]
        b = c.boom
        pivot = k3.pivot_offset(b.pivot_distance, b.pivot_angle)
        e = k3.boom_axes(f3.level_ship(), x[0], x[1])[0]
        y_c = pivot[1] + 0.5 * b.length * e[1]
        y_g = (
            pivot[1]
            + b.length * e[1]
            + c.cargo.cable_length * k3.cable_direction(x[2], x[3], x[0])[1]
        )
        return kinetic + c.cargo.gravity * (b.mass * y_c + c.cargo.mass * y_g)

    e0 = energy()
    simulator.AdvanceTo(3.0)
    x = context.get_continuous_state_vector().CopyToVector()
    assert abs(x[1] - 0.8) > 0.1  # the boom fell
    assert abs(energy() - e0) < 1e-7 * abs(e0)


def test_inertias_and_holding_torque_match_the_plant():
    c = params.tacs1_3d(slew_angle=0.4)
    slew, luff = effective_inertias(c)
    assert slew == pytest.approx(slew_inertia(c.crane, c.slew.house_inertia), rel=1e-12)
    assert luff == pytest.approx(c.crane.effective_boom_inertia, rel=1e-12)
    tau_s, tau_l = holding_torques_3d(c, 0.4, c.boom.luff_angle)
    assert tau_s == pytest.approx(0.0, abs=1e-6)
    assert tau_l == pytest.approx(static_luff_moment(c.crane), rel=1e-12)


def test_systems_convert_to_autodiff_and_planes_decouple():
    c = params.tacs1_3d(slew_angle=deg(45.0))
    assert Crane3dPlant(c).ToAutoDiffXd() is not None
    assert SwingFeedbackLaw3d(c, SwingFeedback(LAW, LAW)).ToAutoDiffXd() is not None
    linear = linearize_open_loop_3d(c, SwingFeedback(LAW, LAW))
    w0 = c.cargo.natural_frequency
    assert plane_coupling(linear, [0.5 * w0, w0, 2 * w0]) < 1e-12
    # The out-of-plane input does reach the out-of-plane output.
    g = linear.C() @ np.linalg.solve(1j * w0 * np.eye(linear.A().shape[0]) - linear.A(), linear.B())
    assert abs(g[3, 3]) > 1e-3


def test_s_curve_profile():
    traj = profile_trajectory(0.2, [Move(1.0, 4.0, 1.2), Move(6.0, 2.0, -0.3)])
    rate, accel = traj.derivative(1), traj.derivative(2)
    for t in np.linspace(0.0, 9.0, 37):
        move = (1.0, 4.0, 0.2, 1.2) if t < 5.5 else (6.0, 2.0, 1.2, -0.3)
        v, r, a = s_curve(t, *move)
        assert traj.value(t)[0, 0] == pytest.approx(v, abs=1e-9)
        assert rate.value(t)[0, 0] == pytest.approx(r, abs=1e-8)
        assert accel.value(t)[0, 0] == pytest.approx(a, abs=1e-7)
    ts = np.linspace(1.0, 5.0, 4001)
    assert max(s_curve(t, 1.0, 4.0, 0.0, 1.0)[1] for t in ts) == pytest.approx(
        PEAK_RATE / 4, rel=1e-6
    )
    assert max(s_curve(t, 1.0, 4.0, 0.0, 1.0)[2] for t in ts) == pytest.approx(
        PEAK_ACCELERATION / 16, rel=1e-4
    )
    with pytest.raises(ParameterError, match="without overlap"):
        OperatorCommands(slew=(Move(0.0, 10.0, 1.0), Move(5.0, 1.0, 0.0)))
    with pytest.raises(ParameterError, match="radius"):
        OperatorCommands(luff=(Move(0.0, 10.0, 100.0),)).luff_moves(36.9)
    with pytest.raises(ParameterError, match="duration"):
        Move(0.0, 0.0, 1.0)


def test_slew_rate_limit_holds_and_is_reported():
    """A 90 deg slew asked in 10 s (peak 0.29 rad/s) on a 0.1 rad/s drive: the boom slews no
    faster than the limit (plus the servo's small overshoot) and the run reports the time at
    the limit."""
    c = params.tacs1_3d()
    op = OperatorCommands(slew=(Move(1.0, 10.0, math.pi / 2),))
    run = build_crane3d_diagram(c, calm(), None, op).simulate(30.0)
    assert np.max(run.sigma_dot) < 1.05 * c.limits.slew_rate
    assert run.events["slew_rate_saturated_s"] > 5.0
    assert run.events["luff_rate_saturated_s"] == 0.0
    assert run.sigma[-1] == pytest.approx(math.pi / 2, abs=0.02)


def test_strike_geometry_reduces_to_planar_and_refuses_a_start_above_the_boom():
    c = params.tacs1_3d()
    d = build_crane3d_diagram(c, calm())
    context = d.initial_context(theta0=0.3)
    monitor = d.strike_monitor()
    side, gap = monitor.geometry(context)
    assert side == pytest.approx(boom_line_side(0.3, c.boom.luff_angle), rel=1e-12)
    assert gap > 0
    with pytest.raises(ValueError, match="on, above"):
        d.simulate(1.0, theta0=c.boom.luff_angle + math.pi / 2 + 0.1)
    assert segment_distance((1.0, 1.0, 0.0), (0.0, 0.0, 0.0), (2.0, 0.0, 0.0)) == 1.0
    assert segment_distance((3.0, 0.0, 5.0), (0.0, 0.0, 0.0), (0.0, 0.0, 1.0)) == 5.0


def test_unreachable_target_is_refused():
    c = params.tacs1_3d()
    law = SwingFeedbackLaw3d(c, SwingFeedback(DelayedFeedback(0.9, 2.5, 0.05)))
    context = law.CreateDefaultContext()
    for port in law.ship_inputs:
        port.FixValue(context, np.zeros(3))
    law.hoist_input.FixValue(context, [c.cargo.cable_length, 0.0, 0.0])
    law.slew_command_input.FixValue(context, np.zeros(3))
    law.luff_command_input.FixValue(context, [c.boom.luff_angle, 0.0, 0.0])
    law.delayed_cable_input.FixValue(context, [1.4, 0.0, 0.0])
    law.delayed_out_of_plane_input.FixValue(context, np.zeros(3))
    with pytest.raises(UnreachableTipTarget, match="beyond the boom's reach"):
        law.references_output.Eval(context)


def test_bad_3d_parameters():
    with pytest.raises(ParameterError, match="slew_rate"):
        ActuatorLimits(slew_rate=0.0)
    with pytest.raises(ParameterError, match="slew_angle"):
        params.tacs1_3d(slew_angle=4.0)
    with pytest.raises(ParameterError, match="equal to the luff law"):
        SwingFeedback(LAW, DelayedFeedback(0.05, 2.5, 0.01))
    with pytest.raises(ParameterError, match="at least one"):
        SwingFeedback(None, None)
    with pytest.raises(ParameterError, match="hoist target"):
        OperatorCommands(hoist=(Move(0.0, 1.0, 0.01),))


def test_scheduled_delay_line_is_drakes_delay_at_constant_length_and_follows_the_hoist():
    from pydrake.systems.analysis import Simulator as Sim
    from pydrake.systems.primitives import DiscreteTimeDelay, LogVectorOutput, Sine

    from cranedrake.systems import ScheduledDelayLine, scheduled_steps

    def run(length, steps=10):
        builder = DiagramBuilder()
        source = builder.AddSystem(Sine([1.0] * 3, [1.3] * 3, [0.2] * 3, True))
        drake = builder.AddSystem(DiscreteTimeDelay(0.05, steps, 3))
        line = builder.AddSystem(ScheduledDelayLine(0.05, 10, 27.0, 30, 3))
        hoist = builder.AddSystem(ConstantVectorSource([length, 0.0, 0.0]))
        builder.Connect(source.get_output_port(0), drake.get_input_port())
        builder.Connect(source.get_output_port(0), line.signal_input)
        builder.Connect(hoist.get_output_port(), line.hoist_input)
        logs = [
            LogVectorOutput(p, builder, 0.01)
            for p in (drake.get_output_port(), line.delayed_output)
        ]
        simulator = Sim(builder.Build())
        simulator.AdvanceTo(3.0)
        return [log.FindLog(simulator.get_context()) for log in logs]

    drake, line = run(27.0)
    assert np.array_equal(drake.data(), line.data())
    # A quarter of the length, half the period: half the delay, Drake's delay of 5 samples.
    assert scheduled_steps(27.0 / 4, 27.0, 10, 30) == 5
    drake5, quarter = run(27.0 / 4, steps=5)
    late = quarter.sample_times() > 0.6  # after both lines have filled with samples
    assert np.array_equal(drake5.data()[:, late], quarter.data()[:, late])
    assert ScheduledDelayLine(0.05, 10, 27.0, 30, 3).ToAutoDiffXd() is not None


def test_out_of_plane_swing_is_mirror_symmetric_at_the_pendulum_frequency():
    """On a still ship with the boom held by stiff servos (poles at 40 w0), a cargo released
    out of the plane swings as a pendulum on a spring: the slew PD's stiffness k_p seen at the
    tip, k_p / rho^2 (rho = L cos beta), in series with the pendulum's m g / l, gives
    T sqrt(1 + m g rho^2 / (l k_p)) (0.15 % over T here). The mirrored release gives the
    mirrored motion."""
    c = params.slewing(
        params.tacs1(pole_over_omega0=40.0), 4.0e5, pole_over_omega0=40.0, limits=ActuatorLimits()
    )
    d = build_crane3d_diagram(c, calm())
    plus = d.simulate(4 * c.cargo.period, theta0=0.02, phi0=0.03)
    minus = d.simulate(4 * c.cargo.period, theta0=0.02, phi0=-0.03)
    assert np.allclose(plus.phi, -minus.phi, atol=1e-12)
    assert np.allclose(plus.theta, minus.theta, atol=1e-12)
    assert np.allclose(plus.sigma, -minus.sigma, atol=1e-12)
    x, t = plus.phi, plus.t
    i = np.flatnonzero(np.sign(x[1:]) != np.sign(x[:-1]))
    crossings = t[i] - x[i] * (t[i + 1] - t[i]) / (x[i + 1] - x[i])
    period = 2 * np.mean(np.diff(crossings))
    rho = c.boom.length * np.cos(c.boom.luff_angle)
    m, g, l = c.cargo.mass, c.cargo.gravity, c.cargo.cable_length
    spring = c.cargo.period * np.sqrt(1 + m * g * rho**2 / (l * c.slew.pid.kp))
    assert period == pytest.approx(spring, rel=2e-4)
    assert period > c.cargo.period * (1 + 1e-3)


def test_held_boom_modes_pd_slew_is_passive_pid_luff_feeds_slowly():
    """Uncontrolled, the boom held by its servos: the slew PD's compliance damps the
    out-of-plane swing; the luff PID's integral feeds the in-plane one, slowly (an e-folding
    time of more than half an hour). A PID on the slew (poles at 5 w0) would feed the
    out-of-plane swing 16 times faster than the luff's."""
    from cranedrake.stability.crane3d import held_crane_modes

    c = params.tacs1_3d()
    w0 = c.cargo.natural_frequency
    inplane, outplane = held_crane_modes(c)
    assert outplane.real < -1e-3
    assert 0 < inplane.real < 1.0 / 1800.0
    assert inplane.imag == pytest.approx(w0, rel=0.01)
    pid_slew = params.Crane3d(
        c.crane,
        params.Slew(
            c.slew.house_inertia,
            params.PidGains.triple_pole(slew_inertia(c.crane, c.slew.house_inertia), 5 * w0),
        ),
        c.limits,
    )
    assert held_crane_modes(pid_slew)[1].real > 10 * inplane.real
    gains = params.PidGains.double_pole_pd(2.0, 3.0)
    assert np.allclose(np.roots([2.0, gains.kd, gains.kp]), [-3.0, -3.0])


def test_both_free_references_in_closed_form_match_a_root_finder():
    """With both drives free, ``boom_reference_3d`` puts the boom in closed form (|P - O| = L).
    SciPy's fsolve on the tip's horizontal position, written here from the boom's axes, finds
    the same angles on random rolled, pitched, yawed ships, to round-off."""
    from scipy.optimize import fsolve

    crane = params.tacs1_3d(slew_angle=0.4)
    b = crane.crane.boom
    rng = np.random.default_rng(1)
    for _ in range(50):
        r = rng.normal(size=(6, 3)) * [0.5, 0.1, 0.01]
        r[3:] *= 0.05  # roll, pitch, yaw of a few degrees
        ship = f3.ship_frame(*(tuple(r[i]) for i in (3, 4, 5, 0, 1, 2)))
        centre = k3.swing_centre(ship, b.pivot_distance, b.pivot_angle)
        slew_c = (0.4 + 0.3 * rng.normal(), 0.0, 0.0)
        luff_c = (b.luff_angle + 0.1 * rng.normal(), 0.0, 0.0)
        targets = k3.swing_targets(
            (0.05 * rng.normal(), 0.0, 0.0),
            (0.05 * rng.normal(), 0.0, 0.0),
            luff_c,
            1.355,
            1.355,
            b.length,
        )
        slew, luff, miss = k3.boom_reference_3d(
            ship,
            centre,
            slew_c,
            targets,
            (slew_c, luff_c),
            (True, True),
            b.pivot_distance,
            b.pivot_angle,
            b.length,
        )
        pivot = f3.ship_point(ship, k3.pivot_offset(b.pivot_distance, b.pivot_angle))[0]
        c, s = np.cos(slew_c[0]), np.sin(slew_c[0])

        def residual(x, ship=ship, pivot=pivot, centre=centre, targets=targets, c=c, s=s):
            e = k3.boom_axes(ship, x[0], x[1])[0]
            px, pz = pivot[0] + b.length * e[0], pivot[2] + b.length * e[2]
            vx, vz = px - centre[0][0], pz - centre[1][0]
            return [c * vx - s * vz - targets[0][0], s * vx + c * vz - targets[1][0]]

        root = fsolve(residual, [slew_c[0], luff_c[0]], xtol=1e-12)
        assert abs(root[0] - slew[0]) < 1e-11 and abs(root[1] - luff[0]) < 1e-11
        assert miss < 1e-9
