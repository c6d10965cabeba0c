"""Drake's linearization of the crane loop, closed through a sampled delay line (the
cross-check of ``cranedrake.stability``).

The continuous part of the crane diagram (ship at rest, boom and cargo, the law, and with
the PID drive the boom servo) is linearized by ``Linearize`` about the hanging equilibrium,
discretized by ``DiscreteTimeApproximation`` at the delay's sample period h, and closed with
the delay line as a shift register: Drake's ``DiscreteTimeDelay(h, N)`` holds N + 1 samples
b_0 (newest) .. b_N (oldest, the output), so the sampled loop is

    x' = Ad x + Bd b_N,   b_0' = C x' + D b_N,   b_j' = b_{j-1}  (j = 1..N).

Its eigenvalues z map to characteristic roots s = ln(z) / h, which converge to those of the
delay equation as h -> 0 with N h = tau (at first order: the sampled feedback lags by
tau + h/2 on average).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.systems.analysis import DiscreteTimeApproximation
from pydrake.systems.primitives import Linearize

from cranedrake.builders import BoomDrive, build_crane_diagram
from cranedrake.params import Crane, DelayedFeedback, ShipMotion


def linearize_opened(handles, input_name: str, output_name: str):
    """Drake's ``Linearize`` of a crane diagram built with ``close_loop=False`` (its handles),
    about its ``initial_context()`` (the hanging equilibrium on a still ship), from the
    exported input ``input_name`` to the output ``output_name``."""
    diagram = handles.diagram
    if not diagram.IsDifferentialEquationSystem():
        raise RuntimeError("the opened crane loop should be purely continuous")
    return Linearize(
        diagram,
        handles.initial_context(),
        input_port_index=diagram.GetInputPort(input_name).get_index(),
        output_port_index=diagram.GetOutputPort(output_name).get_index(),
    )


def linearize_open_loop(crane: Crane, feedback: DelayedFeedback, drive: BoomDrive):
    """The continuous crane loop opened at the delay, linearized about the hanging
    equilibrium: input the delayed cable signal [theta, theta', theta''], output the cable
    signal. Returns Drake's ``LinearSystem``. The diagram is built of the Python LeafSystems
    (``compiled=False``): the compiled twins carry placeholder states
    (``systems.compiled.CompiledSystem``) that ``Linearize`` would add as zero modes."""
    return linearize_opened(
        build_crane_diagram(crane, ShipMotion(), feedback, drive, close_loop=False, compiled=False),
        "delayed_cable",
        "cable",
    )


def sampled_loop_matrix(linear_system, feedback: DelayedFeedback) -> np.ndarray:
    """The closed sampled loop's state-transition matrix (see the module docstring)."""
    h, n = feedback.sample_period, feedback.delay_steps
    disc = DiscreteTimeApproximation(linear_system, h)
    ad, bd, c, d = disc.A(), disc.B(), disc.C(), disc.D()
    nx, ny = ad.shape[0], c.shape[0]
    size = nx + ny * (n + 1)
    m = np.zeros((size, size))
    oldest = slice(nx + ny * n, size)
    m[:nx, :nx] = ad
    m[:nx, oldest] = bd
    m[nx : nx + ny, :nx] = c @ ad
    m[nx : nx + ny, oldest] = c @ bd + d
    m[nx + ny :, nx : nx + ny * n] = np.eye(ny * n)
    return m


@dataclass
class SampledRoot:
    sample_period: float
    root: complex  # ln(z) / h of the eigenvalue of largest modulus
    modulus: float


def sampled_rightmost_root(
    crane: Crane, feedback: DelayedFeedback, drive: BoomDrive = BoomDrive.IDEAL
) -> SampledRoot:
    """The rightmost characteristic root of the sampled, linearized crane loop."""
    z = np.linalg.eigvals(
        sampled_loop_matrix(linearize_open_loop(crane, feedback, drive), feedback)
    )
    big = z[np.argmax(np.abs(z))]
    if big.imag < 0:
        big = big.conjugate()
    return SampledRoot(
        feedback.sample_period, complex(np.log(big) / feedback.sample_period), float(abs(big))
    )


def convergence(
    crane: Crane,
    gain: float,
    delay: float,
    steps=(50, 100, 200),
    drive: BoomDrive = BoomDrive.IDEAL,
) -> list[SampledRoot]:
    """``sampled_rightmost_root`` at h = tau / N for each N in ``steps``."""
    return [
        sampled_rightmost_root(crane, DelayedFeedback(gain, delay, delay / n), drive) for n in steps
    ]


def observed_order(errors) -> float:
    """Order p from errors at h, h/2, h/4: log2 of the mean ratio of successive errors."""
    e = np.abs(np.asarray(errors, dtype=float))
    return float(np.mean(np.log2(e[:-1] / e[1:])))
