"""The boom PID: triple-pole gain design and Drake's PidController on the boom."""

import numpy as np
import pytest
from pydrake.systems.primitives import Linearize

from cranedrake import params
from cranedrake.systems import make_boom_pid


def test_triple_pole_gains_place_the_poles():
    inertia, pole = 3.4e7, 2.9
    g = params.PidGains.triple_pole(inertia, pole)
    roots = np.roots([inertia, g.kd, g.kp, g.ki])
    np.testing.assert_allclose(roots, [-pole] * 3, rtol=1e-4)


def test_preset_gains_follow_the_effective_inertia():
    crane = params.tacs1()
    pole = params.BOOM_POLE_OVER_OMEGA0 * crane.cargo.natural_frequency
    expected = params.PidGains.triple_pole(crane.effective_boom_inertia, pole)
    assert crane.pid == expected


def test_pid_is_drakes_and_converts_to_autodiff():
    gains = params.PidGains(kp=2.0, ki=0.5, kd=0.3)
    pid = make_boom_pid(gains)
    assert pid.ToAutoDiffXd() is not None
    ctx = pid.CreateDefaultContext()
    pid.get_input_port_estimated_state().FixValue(ctx, [0.1, 0.2])
    pid.get_input_port_desired_state().FixValue(ctx, [0.3, -0.1])
    ctx.get_mutable_continuous_state_vector().SetFromVector([0.4])
    u = pid.get_output_port_control().Eval(ctx)[0]
    assert u == pytest.approx(2.0 * 0.2 + 0.5 * 0.4 + 0.3 * (-0.3))
    lin = Linearize(
        pid,
        ctx,
        input_port_index=pid.get_input_port_desired_state().get_index(),
        output_port_index=pid.get_output_port_control().get_index(),
        equilibrium_check_tolerance=np.inf,
    )
    np.testing.assert_allclose(lin.D(), [[2.0, 0.3]])


def test_negative_gain_refused():
    with pytest.raises(ValueError, match="kp"):
        params.PidGains(kp=-1.0, ki=0.0, kd=0.0)
    with pytest.raises(ValueError, match="pole"):
        params.PidGains.triple_pole(1.0, 0.0)
