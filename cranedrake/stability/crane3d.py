"""Linear stability of the 3-D crane's loop, from Drake's linearization (the 3-D twin of
``cranedrake.stability.linearization``).

The continuous part of the 3-D diagram (still ship, plant, both laws, both servos, no actuator
limits) is opened at the delay lines (``build_crane3d_diagram(close_loop=False)``: input
``delayed_swing`` = the delayed [theta, theta', theta'', phi_c, phi_c', phi_c''], output
``swing``), linearized about the hanging equilibrium with ``Linearize``, discretized at the
sample period h and closed through the two delay lines as shift registers (tau / h and tau_s / h
samples), as the planar loop is.

At the hanging equilibrium the planes decouple: the cross transfer functions (in-plane input to
out-of-plane output and back) vanish (``plane_coupling``), so the 3-D loop's characteristic roots
are the in-plane loop's and the out-of-plane loop's. On a level ship the out-of-plane cargo
equation is the in-plane one (phi_c'' + 2 mu phi_c' + w0^2 phi_c = -t_P''/l for the tangential
tip motion t_P), so with a tip that follows t_P = k_s l sin phi_c(t - tau_s) exactly its
characteristic function is eq 5.6's, with (k_s, tau_s): the stability chart of the slew gain is
Fig 5.2's, moved by the slew servo's tracking (``slew_chart`` computes both).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.systems.analysis import DiscreteTimeApproximation
from pydrake.systems.framework import InputPortSelection, OutputPortSelection
from pydrake.systems.primitives import Linearize

from cranedrake import stability
from cranedrake.builders.crane3d import build_crane3d_diagram
from cranedrake.params import ActuatorLimits, DelayedFeedback, SwingFeedback
from cranedrake.params.crane3d import Crane3d
from cranedrake.seas.ship_motion import calm
from cranedrake.stability.linearization import linearize_opened


def _unlimited(crane: Crane3d) -> Crane3d:
    return Crane3d(crane.crane, crane.slew, ActuatorLimits(), crane.slew_angle)


def linearize_open_loop_3d(crane: Crane3d, feedback: SwingFeedback):
    """The continuous 3-D loop opened at the delay lines, linearized about the hanging
    equilibrium (input ``delayed_swing``, output ``swing``, 6 each). Limits are left out (at
    the equilibrium none is reached). Returns Drake's ``LinearSystem``."""
    return linearize_opened(
        build_crane3d_diagram(_unlimited(crane), calm(), feedback, close_loop=False),
        "delayed_swing",
        "swing",
    )


def held_crane_modes(crane: Crane3d) -> tuple[complex, complex]:
    """The rightmost in-plane and out-of-plane roots of the uncontrolled crane, its boom held
    by the servos on a still ship (the whole diagram linearized, no limits): (in-plane,
    out-of-plane), told apart by their eigenvectors' share in theta and phi_c. A servo with
    an integral term can feed a slow swing (a positive real part)."""
    handles = build_crane3d_diagram(_unlimited(crane), calm())
    linear = Linearize(
        handles.diagram,
        handles.initial_context(),
        InputPortSelection.kNoInput,
        OutputPortSelection.kNoOutput,
    )
    z, vectors = np.linalg.eig(linear.A())
    index = _plant_state_index(handles)
    modes = []
    for coordinate in (2, 3):  # theta, phi_c
        share = np.abs(vectors[index + coordinate]) + np.abs(vectors[index + 4 + coordinate])
        pick = [i for i in range(z.size) if share[i] > 0.5 * np.max(share) and z[i].imag > 0]
        modes.append(complex(max((z[i] for i in pick), key=lambda x: x.real)))
    return modes[0], modes[1]


def _plant_state_index(handles) -> int:
    """Where the plant's 8 states sit in the diagram's continuous state."""
    context = handles.diagram.CreateDefaultContext()
    marker = np.arange(1.0, 9.0) * 1e3
    handles.plant.GetMyMutableContextFromRoot(context).SetContinuousState(marker)
    x = context.get_continuous_state_vector().CopyToVector()
    return int(np.flatnonzero(x == marker[0])[0])


def plane_coupling(linear_system, frequencies) -> float:
    """The largest |cross transfer| / |direct transfer| of the opened loop over
    ``frequencies`` [rad/s]: in-plane inputs to out-of-plane outputs and back (0 when the planes
    decouple)."""
    a, b, c, d = linear_system.A(), linear_system.B(), linear_system.C(), linear_system.D()
    worst = 0.0
    for w in frequencies:
        g = c @ np.linalg.solve(1j * w * np.eye(a.shape[0]) - a, b) + d
        direct = max(np.abs(g[:3, :3]).max(), np.abs(g[3:, 3:]).max())
        cross = max(np.abs(g[:3, 3:]).max(), np.abs(g[3:, :3]).max())
        worst = max(worst, cross / direct)
    return float(worst)


def sampled_loop_matrix_3d(linear_system, h: float, steps: tuple[int, int]) -> np.ndarray:
    """The closed sampled loop's state-transition matrix with two delay lines (N_in + 1 and
    N_out + 1 samples of 3 signals each; ``steps`` = (N_in, N_out)), as
    ``linearization.sampled_loop_matrix``."""
    disc = DiscreteTimeApproximation(linear_system, h)
    ad, bd, c, d = disc.A(), disc.B(), disc.C(), disc.D()
    nx = ad.shape[0]
    sizes = [3 * (n + 1) for n in steps]
    size = nx + sum(sizes)
    m = np.zeros((size, size))
    starts = [nx, nx + sizes[0]]
    oldest = [slice(s + 3 * n, s + 3 * n + 3) for s, n in zip(starts, steps)]
    m[:nx, :nx] = ad
    for j in range(2):
        m[:nx, oldest[j]] = bd[:, 3 * j : 3 * j + 3]
    for i, (s, n) in enumerate(zip(starts, steps)):
        rows = slice(s, s + 3)
        m[rows, :nx] = c[3 * i : 3 * i + 3] @ ad
        for j in range(2):
            m[rows, oldest[j]] = (
                c[3 * i : 3 * i + 3] @ bd[:, 3 * j : 3 * j + 3]
                + d[3 * i : 3 * i + 3, 3 * j : 3 * j + 3]
            )
        m[s + 3 : s + 3 * (n + 1), s : s + 3 * n] = np.eye(3 * n)
    return m


def rightmost_root_3d(linear_system, h: float, steps: tuple[int, int]) -> complex:
    """ln(z) / h of the closed sampled loop's eigenvalue of largest modulus."""
    z = np.linalg.eigvals(sampled_loop_matrix_3d(linear_system, h, steps))
    big = z[np.argmax(np.abs(z))]
    return complex(np.log(big if big.imag >= 0 else big.conjugate()) / h)


@dataclass
class SlewChart:
    """The out-of-plane loop's rightmost root over (k_s, tau_s): ``drake`` from the sampled,
    linearized 3-D loop (the luff law at the gains given, so its plane stays stable), ``eq56``
    from eq 5.6's characteristic function with (k_s, tau_s) (``stability.rightmost_root``)."""

    gains: np.ndarray
    delays: np.ndarray
    drake: np.ndarray  # (gains, delays) complex
    eq56: np.ndarray

    def stable(self, which: str = "drake") -> np.ndarray:
        return getattr(self, which).real < 0


def slew_chart(
    crane: Crane3d, gains, delays, luff: DelayedFeedback, sample_period: float = 0.05
) -> SlewChart:
    """Rightmost out-of-plane roots over the slew gains and delays (``SlewChart``). The in-plane
    loop runs with ``luff`` (its roots are separate: the planes decouple); the out-of-plane
    root is the rightmost of the closed loop with the in-plane delay line included, told apart
    by its eigenvector's share in the out-of-plane delay line."""
    gains, delays = np.asarray(gains, float), np.asarray(delays, float)
    drake = np.zeros((gains.size, delays.size), complex)
    eq56 = np.zeros_like(drake)
    w0, mu = crane.cargo.natural_frequency, crane.cargo.damping
    n_in = int(round(luff.delay / sample_period))
    for i, k in enumerate(gains):
        slew = DelayedFeedback(k, delays[0], sample_period)
        linear = linearize_open_loop_3d(
            crane,
            SwingFeedback(DelayedFeedback(luff.gain, n_in * sample_period, sample_period), slew),
        )
        nx = linear.A().shape[0]
        for j, tau in enumerate(delays):
            n_out = int(round(tau / sample_period))
            m = sampled_loop_matrix_3d(linear, sample_period, (n_in, n_out))
            z, vectors = np.linalg.eig(m)
            out_rows = slice(nx + 3 * (n_in + 1), m.shape[0])
            share = np.linalg.norm(vectors[out_rows], axis=0) / np.linalg.norm(vectors, axis=0)
            candidates = np.flatnonzero(share > 0.5)
            big = z[candidates[np.argmax(np.abs(z[candidates]))]]
            drake[i, j] = np.log(big if big.imag >= 0 else big.conjugate()) / sample_period
            eq56[i, j] = stability.rightmost_root(k, n_out * sample_period, w0, mu)
    return SlewChart(gains, delays, drake, eq56)
