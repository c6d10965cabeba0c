"""Stick-slip friction (Karnopp) against a block on a ramp, and the boom's holding torque."""

import math

import numpy as np
import pytest
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import Adder, ConstantVectorSource, Gain, Integrator

from cranedrake import params
from cranedrake.builders.parts import simulator_config
from cranedrake.systems import (
    BoomHoldingTorque,
    StickSlipFriction,
    boom_cargo_accelerations,
    holding_torque,
    holding_torque_now,
)

G = 9.81


def _block_on_ramp(slope, mu_s, mu_k, push=0.0, mass=2.0, horizon=2.0):
    """A block on a ramp of ``slope`` [rad]: m x'' = F_push + F_f - m g sin(slope), x up the
    slope; F_hold = m g sin(slope) holds it still. Returns (t, x, v) sampled."""
    normal = mass * G * math.cos(slope)
    builder = DiagramBuilder()
    friction = builder.AddSystem(StickSlipFriction(mu_s * normal, mu_k * normal, 0.0, 1e-5))
    drive = builder.AddSystem(ConstantVectorSource([push]))
    hold = builder.AddSystem(ConstantVectorSource([mass * G * math.sin(slope)]))
    weight = builder.AddSystem(ConstantVectorSource([-mass * G * math.sin(slope)]))
    total = builder.AddSystem(Adder(2, 1))
    accel = builder.AddSystem(Gain(1.0 / mass, 1))
    vel = builder.AddSystem(Integrator(1))
    pos = builder.AddSystem(Integrator(1))
    builder.Connect(drive.get_output_port(), friction.drive_input)
    builder.Connect(hold.get_output_port(), friction.holding_input)
    builder.Connect(vel.get_output_port(), friction.rate_input)
    builder.Connect(friction.net_output, total.get_input_port(0))
    builder.Connect(weight.get_output_port(), total.get_input_port(1))
    builder.Connect(total.get_output_port(), accel.get_input_port())
    builder.Connect(accel.get_output_port(), vel.get_input_port())
    builder.Connect(vel.get_output_port(), pos.get_input_port())
    diagram = builder.Build()
    simulator = Simulator(diagram)
    ApplySimulatorConfig(simulator_config("runge_kutta3", 1e-3, 1e-9), simulator)
    ctx = simulator.get_mutable_context()
    ts, xs, vs = [], [], []
    for t in np.linspace(0.0, horizon, 41):
        simulator.AdvanceTo(t)
        ts.append(t)
        xs.append(pos.GetMyContextFromRoot(ctx).get_continuous_state_vector()[0])
        vs.append(vel.GetMyContextFromRoot(ctx).get_continuous_state_vector()[0])
    return np.array(ts), np.array(xs), np.array(vs)


def test_a_block_sticks_below_the_breakaway_slope():
    """tan(slope) < mu_s: it stays where it is (the Karnopp band holds it exactly)."""
    _, x, v = _block_on_ramp(math.radians(20.0), mu_s=0.5, mu_k=0.3)
    assert np.max(np.abs(x)) < 1e-9 and np.max(np.abs(v)) < 1e-9


def test_a_block_slides_down_at_the_sliding_level_s_acceleration():
    """tan(slope) > mu_s: it slides down with x'' = -g (sin(slope) - mu_k cos(slope)),
    x = a t^2 / 2 (the band, 1e-5 m/s, shifts the start by about band / a)."""
    slope, mu_s, mu_k = math.radians(35.0), 0.6, 0.3
    t, x, _ = _block_on_ramp(slope, mu_s, mu_k)
    a = -G * (math.sin(slope) - mu_k * math.cos(slope))
    assert np.max(np.abs(x - 0.5 * a * t**2)) < 1e-4 * abs(0.5 * a * t[-1] ** 2)


def test_a_push_breaks_it_away_only_beyond_the_breakaway_force():
    slope, mu_s, mu_k, m = math.radians(10.0), 0.5, 0.3, 2.0
    normal, hold = m * G * math.cos(slope), m * G * math.sin(slope)
    _, x, _ = _block_on_ramp(slope, mu_s, mu_k, push=hold + 0.95 * mu_s * normal, mass=m)
    assert np.max(np.abs(x)) < 1e-9  # 95 % of breakaway: stuck
    t, x, _ = _block_on_ramp(slope, mu_s, mu_k, push=hold + 1.05 * mu_s * normal, mass=m)
    a = (1.05 * mu_s - mu_k) * normal / m  # up the slope, against the sliding level
    assert x[-1] == pytest.approx(0.5 * a * t[-1] ** 2, rel=1e-3)


def test_the_boom_s_holding_torque_is_the_plant_s_and_stops_it():
    crane = params.tacs1()
    p = crane.numbers
    rng = np.random.default_rng(1)
    for _ in range(10):
        q, v = (
            (0.5 + rng.uniform(-0.2, 0.2), rng.uniform(-0.3, 0.3)),
            tuple(rng.uniform(-0.2, 0.2, 2)),
        )
        roll, heave, sway = (tuple(rng.uniform(-1, 1, 3) * s) for s in (0.02, 0.3, 0.2))
        tau = holding_torque_now(q, v, roll, heave, sway, p)
        assert boom_cargo_accelerations(q, v, roll, heave, tau, p, sway)[0] == pytest.approx(
            0.0, abs=1e-9
        )
    still = (0.0, 0.0, 0.0)
    assert holding_torque_now((0.5, 0.1), (0.0, 0.0), still, still, still, p) == pytest.approx(
        holding_torque(0.5, 0.1, crane), rel=1e-12
    )
    system = BoomHoldingTorque(crane)
    assert system.ToAutoDiffXd().num_input_ports() == 5
    assert StickSlipFriction(2.0, 1.0).ToAutoDiffXd().num_output_ports() == 1
    with pytest.raises(ValueError, match="breakaway must be >= the coulomb level"):
        StickSlipFriction(1.0, 2.0)
