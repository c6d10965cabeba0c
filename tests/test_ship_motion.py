"""ShipMotionSource: values, rates and accelerations of each harmonic; AutoDiff."""

import numpy as np
import pytest
from pydrake.autodiffutils import AutoDiffXd

from cranedrake import params
from cranedrake.systems import ShipMotionSource, ShipMotionSource_

MOTION = params.ShipMotion(
    roll=params.Harmonic(0.02, 0.1, 0.3),
    pitch=params.Harmonic(0.01, 0.2, -1.0),
    heave=params.Harmonic(0.3, 0.19, 1.2),
)


def _eval(source, t):
    ctx = source.CreateDefaultContext()
    ctx.SetTime(t)
    return {
        name: getattr(source, f"{name}_output").Eval(ctx) for name in ("roll", "pitch", "heave")
    }


@pytest.mark.parametrize("t", [0.0, 1.7, 12.3])
def test_outputs_are_the_harmonics_and_their_derivatives(t):
    out = _eval(ShipMotionSource(MOTION), t)
    for name in ("roll", "pitch", "heave"):
        h = getattr(MOTION, name)
        w = 2 * np.pi * h.frequency_hz
        arg = w * t + h.phase
        np.testing.assert_allclose(
            out[name],
            [
                h.amplitude * np.sin(arg),
                h.amplitude * w * np.cos(arg),
                -h.amplitude * w * w * np.sin(arg),
            ],
            rtol=1e-14,
        )


def test_rates_are_derivatives_of_values():
    source = ShipMotionSource(MOTION)
    t, dt = 3.1, 1e-6
    lo, mid, hi = _eval(source, t - dt), _eval(source, t), _eval(source, t + dt)
    for name in ("roll", "pitch", "heave"):
        np.testing.assert_allclose(
            (hi[name][:2] - lo[name][:2]) / (2 * dt), mid[name][1:], rtol=1e-6, atol=1e-12
        )


def test_autodiff_gives_time_derivative():
    source = ShipMotionSource(MOTION).ToAutoDiffXd()
    assert isinstance(source, ShipMotionSource_[AutoDiffXd])
    ctx = source.CreateDefaultContext()
    ctx.SetTime(AutoDiffXd(2.0, np.array([1.0])))
    roll = source.GetOutputPort("roll").Eval(ctx)
    assert roll[0].derivatives()[0] == pytest.approx(roll[1].value(), rel=1e-14)


def test_still_ship_and_bad_input():
    out = _eval(ShipMotionSource(params.ShipMotion()), 5.0)
    assert all(np.all(v == 0) for v in out.values())
    with pytest.raises(ValueError, match="frequency_hz"):
        params.Harmonic(1.0, -0.1)
    with pytest.raises(ValueError, match="roll amplitude"):
        params.ShipMotion(roll=params.Harmonic(2.0, 0.1))
    with pytest.raises(TypeError, match="ShipMotion"):
        ShipMotionSource({"roll": 1})
