"""The stationary start of a lane: begin each run on the stationary response to its own sea, so
that no start-up transient is left to wait out.

A lane started at rest reaches its stationary swing only after the lightly damped pendulum's
free oscillation has died away, over its decay time 1 / mu (1000 s for the real-sea damping
``params.REAL_SEA_CARGO_DAMPING``); a warm-up of a few hundred seconds leaves most of it, and
the statistics of the window after it are biased low (an uncontrolled cell at Tp >= 8 s came out
at 0.52-0.87 of its stationary value). Instead:

1. **The lane's own linearisation.** Each lane kind supplies its continuous flow
   x' = f(x, u, d), the very functions its kernel steps (``lanes.planar._flow``,
   ``lanes.crane3d._flow``): u the ship's motions as (value, rate, acceleration) triples and d
   the samples its delay lines release. ``linearize`` differentiates f by central differences
   at the crane's rest (a calm sea, every line holding zeros): A = df/dx, B = df/du, and per
   line E = df/dd. The drives' servos, rate limiters and PID integrators are in it, not only
   the pendulum (the 3-D crane's slew servo gives a little, and moves the tip as much as the
   ship's yaw does).
2. **The closed loop in frequency.** A line of n samples releases the sample n steps old and
   holds it for a step: for e^{i w t}, Z(w) = e^{-i w n h} (1 - e^{-i w h}) / (i w h). It carries
   (theta, theta', theta'') of the state, and in the stationary response theta'' = i w theta'.
   So each motion component U e^{i w t} gives the state X e^{i w t} with

       (i w I - A - sum_lines E Z(w) C(w)) X = B U,   C(w) = [e_theta; e_theta'; i w e_theta'].

3. **The start.** x(0) = x_rest + Re sum X, and every line filled with its angle's samples at
   the times it holds (``stepping.ring_times``).

To first order in the sea's amplitude the run then starts on its stationary path; what is left
is the nonlinear model's departure from the linear one, and (controlled) the sampled law's
small difference from its mean lag. The test (``tests/test_stationary.py``) checks both: the
small-sea run follows the linear response from t = 0, and an uncontrolled cell's time-domain
significant swing equals the stationary spectral value within its sampling error.
"""

from __future__ import annotations

import pickle
from dataclasses import dataclass, replace

import numpy as np

from cranedrake.lanes.stepping import motion_components, ring_start, ring_times, sensed
from cranedrake.params._checks import require
from cranedrake.seas.ship_motion import MotionComponents, calm

__all__ = [
    "Linearization",
    "linearize",
    "lane_linearization",
    "transfer",
    "response",
    "start",
    "apply",
]

#: The central-difference step, relative to 1 (the flows' states and inputs are O(1) in SI).
STEP = 1e-6


@dataclass(frozen=True)
class Linearization:
    """A lane's flow linearised at rest (module docstring): ``a`` (nx, nx), ``b`` (nx, nu),
    ``e`` (lines, nx, 3); ``lines`` per delay line (index of the angle, index of its rate,
    samples n); ``dofs`` the motion's rows (``seas.rao.DOFS`` indices) that u's triples
    stand for; ``x_rest`` the rest state."""

    a: np.ndarray
    b: np.ndarray
    e: np.ndarray
    lines: tuple
    dofs: tuple
    x_rest: np.ndarray


def held(x, lines) -> np.ndarray:
    """(lines, 3): what each delay line releases when the state ``x`` has long been still:
    its angle's value, with no rate and no acceleration."""
    return np.array([[x[i_val], 0.0, 0.0] for i_val, _, _ in lines])


def equilibrium(flow, x0, u0, lines, iterations: int = 30) -> np.ndarray:
    """The state where ``flow`` is still under the constant input ``u0`` (a mean wind), its
    delay lines holding its own angles (``held``): Newton's method from ``x0`` (the rest in
    still air) on central-difference Jacobians; refuses one that does not converge."""
    x = np.asarray(x0, dtype=float).copy()

    def f(z):
        return np.asarray(flow(z, u0, held(z, lines)), dtype=float)

    scale = max(1.0, float(np.max(np.abs(x))))
    for _ in range(iterations):
        r = f(x)
        if float(np.max(np.abs(r))) <= 1e-10 * scale:
            return x
        jac = np.stack([(f(x + dz) - f(x - dz)) / (2 * STEP) for dz in STEP * np.eye(x.size)],
                       axis=1)  # fmt: skip
        x = x - np.linalg.lstsq(jac, r, rcond=None)[0]
    require(float(np.max(np.abs(f(x)))) <= 1e-6 * scale, "stationary start in a wind",
            "a crane that comes to rest under the mean wind (Newton converging)",
            f"|x'| = {float(np.max(np.abs(f(x)))):.3g}")  # fmt: skip
    return x


def linearize(flow, x_rest, dofs, lines, u_rest=None) -> Linearization:
    """Central differences of ``flow(x, u, d)`` (x (nx,), u (3 len(dofs),), d (lines, 3))
    at (x_rest, u_rest, ``held(x_rest)``), u_rest zero by default (a calm sea, still air);
    refuses a rest that is not one (|f| beyond round-off)."""
    x_rest = np.asarray(x_rest, dtype=float)
    nx, nu, nl = x_rest.size, 3 * len(dofs), len(lines)
    u0 = np.zeros(nu) if u_rest is None else np.asarray(u_rest, dtype=float)
    d0 = held(x_rest, lines) if u_rest is not None else np.zeros((nl, 3))
    f0 = np.asarray(flow(x_rest, u0, d0), dtype=float)
    scale = max(1.0, float(np.max(np.abs(x_rest))))
    require(
        np.all(np.isfinite(f0)) and float(np.max(np.abs(f0))) <= 1e-6 * scale,
        "stationary start",
        "a lane whose crane is at rest in a calm sea (|x'| ~ 0 there)",
        f"|x'| = {float(np.max(np.abs(f0))):.3g}",
    )

    # One central-difference Jacobian over z = (x, u, d), split into A, B and the lines' E.
    z0 = np.concatenate([x_rest, u0, d0.ravel()])

    def flow_z(z):
        return np.asarray(flow(z[:nx], z[nx : nx + nu], z[nx + nu :].reshape(nl, 3)))

    step = STEP * np.eye(z0.size)
    jac = np.stack([(flow_z(z0 + dz) - flow_z(z0 - dz)) / (2 * STEP) for dz in step], axis=1)
    a, b = jac[:, :nx], jac[:, nx : nx + nu]
    e = jac[:, nx + nu :].reshape(nx, nl, 3).transpose(1, 0, 2)
    return Linearization(a, b, e, tuple(lines), tuple(dofs), x_rest)


def transfer(lin: Linearization, omega, h: float) -> np.ndarray:
    """(frequencies, nx, dofs): the complex state amplitude per unit amplitude of each motion
    row (``lin.dofs``) at the frequencies ``omega`` [rad/s] (module docstring, step 2: u's
    triple of a row is (1, i w, -w^2) times its amplitude)."""
    w = np.asarray(omega, dtype=float)
    s = 1j * w
    nx, nd = lin.a.shape[0], len(lin.dofs)
    mat = s[:, None, None] * np.eye(nx) - lin.a
    wh = w * h
    with np.errstate(invalid="ignore", divide="ignore"):  # the zero-order hold, 1 at w = 0
        hold = np.where(wh > 0, (1 - np.exp(-1j * wh)) / np.where(wh > 0, 1j * wh, 1), 1.0)
    for line, (i_val, i_rate, n) in enumerate(lin.lines):
        # E C(w): the line's (theta, theta', theta'') = (x_val, x_rate, i w x_rate)
        z = np.exp(-1j * w * n * h) * hold
        e = lin.e[line]  # (nx, 3)
        mat[:, :, i_val] -= z[:, None] * e[None, :, 0]
        mat[:, :, i_rate] -= z[:, None] * (e[None, :, 1] + s[:, None] * e[None, :, 2])
    b = lin.b.reshape(nx, nd, 3)  # u's triples per motion row
    rhs = (
        b[None, :, :, 0]
        + s[:, None, None] * b[None, :, :, 1]
        + (s * s)[:, None, None] * b[None, :, :, 2]
    )
    return np.linalg.solve(mat, rhs)


def response(lin: Linearization, motion, h: float) -> np.ndarray:
    """(components, nx): the complex state amplitude X of each motion component (module
    docstring, step 2), ``transfer`` at its frequency times its rows' amplitudes."""
    m = motion_components(motion)
    c = np.asarray(m.c)[list(lin.dofs)]  # (dofs, n)
    return np.einsum("nxd,dn->nx", transfer(lin, m.omega, h), c)


def start(lin: Linearization, motion, h: float, x_out, rings_out) -> None:
    """Write the stationary start (module docstring, step 3) of one lane: its state into
    ``x_out`` and each line's samples into ``rings_out[line]`` (about the linearisation's
    rest: in a wind, the mean wind's equilibrium)."""
    m = motion_components(motion)
    x = response(lin, m, h)
    x_out[:] = lin.x_rest + x.sum(axis=0).real
    for line, (i_val, _, n) in enumerate(lin.lines):
        # The angle's value, rate and acceleration at the line's times, as a motion's are
        # evaluated (its rate state's amplitude is i w times the angle's: the flow's row).
        angle = MotionComponents(c=x[:, i_val][None, :], omega=m.omega)
        samples = angle.evaluate(ring_times(n, h))[0].T
        samples[:, 0] += lin.x_rest[i_val]
        ring_start(rings_out[line], n, samples=samples)


def _windy(lane):
    """The lane's wind, split: (its mean's velocity [x, z], its gusts as components on the
    ``stepping.WIND_ROWS``), or None in still air or without drag."""
    wind = getattr(lane, "wind", None)
    if wind is None or not any(lane.crane.drag.coefficients):
        return None
    still = np.asarray(wind.omega) == 0.0
    mean = np.asarray(wind.c)[:, still].real.sum(axis=1)
    return mean, MotionComponents(c=np.asarray(wind.c)[:, ~still],
                                  omega=np.asarray(wind.omega)[~still])  # fmt: skip


def _with_gusts(motion: MotionComponents, gusts: MotionComponents) -> MotionComponents:
    """The sensed motion's rows and, below them, the gusts' two rows, each set of components
    zero on the other's rows."""
    rows, n = np.asarray(motion.c).shape
    c = np.zeros((rows + 2, n + gusts.omega.size), dtype=complex)
    c[:rows, :n] = motion.c
    c[rows:, n:] = gusts.c
    return MotionComponents(c=c, omega=np.concatenate([motion.omega, gusts.omega]))


def apply(lanes, arrays: dict, h: float, prepare, flow_of, dofs, lines_of,
          wind_dofs=None) -> None:  # fmt: skip
    """Give every lane of ``lanes`` with ``stationary`` set its stationary start in the
    kernel's ``arrays`` (``x_init`` and ``rings``), the others untouched. A lane kind passes
    its ``prepare``, ``flow_of(arrays)`` (the flow of the first lane of a prepared batch),
    the motion rows its flow reads (of ``stepping.sensed``'s: the measured rows too) and
    ``lines_of(arrays)`` (its lines as in ``Linearization``); a kind whose cargo feels the
    wind, also ``wind_dofs``, those rows and the wind's (``stepping.WIND_ROWS``). One
    linearisation per (crane, feedback, MRU, mean wind).

    In a wind the start is about the mean wind's equilibrium (``equilibrium``: the cargo
    deflected, the drives holding it there, the lines full of the deflected angles), and the
    gusts join the sea in the linear response (the quadratic drag linearised at the mean:
    the gusts' force 2 k U u' and the drag's damping)."""
    cache: dict = {}
    for i, lane in enumerate(lanes):
        if not lane.stationary:
            continue
        windy = _windy(lane) if wind_dofs is not None else None
        mean = None if windy is None else tuple(windy[0])
        key = pickle.dumps((lane.crane, lane.feedback, getattr(lane, "mru", None), mean),
                           protocol=4)  # fmt: skip
        if key not in cache:
            cache[key] = lane_linearization(lane, prepare, flow_of,
                                            dofs if windy is None else wind_dofs, lines_of,
                                            mean)  # fmt: skip
        motion = sensed(lane) if windy is None else _with_gusts(sensed(lane), windy[1])
        start(cache[key], motion, h, arrays["x_init"][i], arrays["rings"][i])


def lane_linearization(lane, prepare, flow_of, dofs, lines_of, wind=None) -> Linearization:
    """The ``Linearization`` of one lane's crane and feedback at rest (its motion ignored; the
    arguments as ``apply``'s): the stationary start's and the 3-D gain design's. ``wind``:
    the mean wind's velocity [x, z] at the cargo, u's last two triples' values; then at the
    equilibrium under it (``equilibrium``)."""
    rest = prepare([replace(lane, motion=calm(), stationary=False)])  # the crane at rest
    flow, lines, x0 = flow_of(rest), lines_of(rest), rest["x_init"][0]
    if wind is None:
        return linearize(flow, x0, dofs, lines)
    u0 = np.zeros(3 * len(dofs))
    u0[-6], u0[-3] = wind
    return linearize(flow, equilibrium(flow, x0, u0, lines), dofs, lines, u0)
