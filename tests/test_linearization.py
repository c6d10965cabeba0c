"""Drake's sampled linearization of the crane loop, and nonlinear free responses, against the
characteristic equation."""

import numpy as np
import pytest

from cranedrake import params, stability
from cranedrake.builders import BoomDrive, build_crane_diagram
from cranedrake.metrics import log_decrement
from cranedrake.stability.linearization import convergence, observed_order

CRANE = params.scale_model()
W0, MU, T = CRANE.cargo.natural_frequency, CRANE.cargo.damping, CRANE.cargo.period


def test_sampled_drake_linearization_converges_to_the_rightmost_root():
    k, tau = 0.5, 0.55
    exact = stability.rightmost_root(k, tau, W0, MU)
    roots = convergence(CRANE, k, tau, steps=(50, 100, 200))
    errors = [abs(r.root - exact) for r in roots]
    assert errors[0] > errors[1] > errors[2]
    # First order: the sampled feedback lags by tau + h/2 on average.
    assert observed_order(errors) == pytest.approx(1.0, abs=0.15)
    assert errors[2] < 0.05 * abs(exact.real)


def test_faster_boom_servo_approaches_the_ideal_boom():
    """The PID boom moves the rightmost root; a faster servo moves it less."""
    k, tau, n = 0.5, 0.55, 100
    ideal = convergence(CRANE, k, tau, (n,))[0].root
    shifts = [
        abs(convergence(params.scale_model(pole), k, tau, (n,), BoomDrive.PID)[0].root - ideal)
        for pole in (5.0, 20.0)
    ]
    assert shifts[1] < shifts[0]
    assert shifts[0] < 0.2 * abs(ideal.real)


def _free_response(k, tau, periods):
    """A 0.01 rad release on a still ship, the boom tip following the law, sampled at
    h = tau / 500."""
    feedback = params.DelayedFeedback(k, tau, tau / 500)
    handles = build_crane_diagram(CRANE, params.ShipMotion(), feedback, BoomDrive.IDEAL)
    return handles.simulate(periods * T, theta0=0.01)


@pytest.mark.parametrize("k, tau", [(0.05, 0.5), (0.2, 0.5), (0.3, 0.404)])
def test_nonlinear_free_response_decays_at_the_predicted_rate(k, tau):
    """The logarithmic decrement of the full nonlinear diagram's free response gives -Re of
    the rightmost root within 3 %, and its frequency within 1 %."""
    run = _free_response(k, tau, 12)
    root = stability.rightmost_root(k, tau, W0, MU)
    late = run.t > 2 * T  # let the faster roots die out
    decrement = log_decrement(run.t[late], run.theta[late])
    assert decrement["sigma"] == pytest.approx(-root.real, rel=0.03)
    assert 2 * np.pi / decrement["period"] == pytest.approx(root.imag, rel=0.01)


def test_at_the_thesis_gains_the_free_response_settles_onto_the_neutral_chain_root():
    """k = 0.5, tau = 0.55 s: the rightmost root is the neutral chain's first, at about
    pi / tau, not the pendulum branch's (which decays faster). The late free response of the
    nonlinear diagram oscillates and decays as the chain root says."""
    k, tau = 0.5, 0.55
    roots = stability.characteristic_roots(k, tau, W0, MU)
    chain, pendulum = roots[0], roots[1]
    assert abs(chain.imag - np.pi / tau) < 0.05 * np.pi / tau
    assert abs(pendulum.imag - W0) < 0.25 * W0 and pendulum.real < chain.real
    run = _free_response(k, tau, 16)
    late = run.t > 8 * T
    decrement = log_decrement(run.t[late], run.theta[late])
    assert 2 * np.pi / decrement["period"] == pytest.approx(chain.imag, rel=0.01)
    assert decrement["sigma"] == pytest.approx(-chain.real, rel=0.03)
