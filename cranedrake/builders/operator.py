"""The crane operator's commands: slew to a new heading, luff to a new radius, hoist up or down,
each on a smooth S-curve, as Drake ``TrajectorySource``s of exact piecewise polynomials.

The S-curve is the quintic that starts and ends at rest with zero acceleration,

    x(t) = a + (b - a) (10 s^3 - 15 s^4 + 6 s^5),   s = (t - t0) / T in [0, 1],

whose peak rate is 15/8 (b - a) / T and peak acceleration 10 / sqrt(3) (b - a) / T^2
(``s_curve``). ``profile_trajectory`` puts moves one after another on one axis; between them the
command holds still.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import TrajectorySource
from pydrake.trajectories import PiecewisePolynomial

from cranedrake.params._checks import finite as _finite
from cranedrake.params._checks import require

#: Peak rate and acceleration of the S-curve per unit move and duration (module docstring).
PEAK_RATE = 15.0 / 8.0
PEAK_ACCELERATION = 10.0 / math.sqrt(3.0)


def s_curve(t, t0, duration, start, end):
    """The S-curve's (value, rate, acceleration) at time ``t`` (scalar-generic inside the move;
    before ``t0`` it is at ``start``, after ``t0 + duration`` at ``end``)."""
    s = (t - t0) / duration
    if s <= 0.0:
        return start, 0.0 * s, 0.0 * s
    if s >= 1.0:
        return end, 0.0 * s, 0.0 * s
    span = end - start
    return (
        start + span * s**3 * (10.0 - 15.0 * s + 6.0 * s * s),
        span * 30.0 * s * s * (1.0 - s) ** 2 / duration,
        span * 60.0 * s * (1.0 - s) * (1.0 - 2.0 * s) / duration**2,
    )


@dataclass(frozen=True)
class Move:
    """One operator move on one axis: from whatever the axis holds at ``start`` [s] to
    ``target`` (rad for a slew, m for a radius or a cable length) in ``duration`` [s]."""

    start: float
    duration: float
    target: float

    def __post_init__(self):
        require(
            _finite(self.start) and self.start >= 0, "move start", ">= 0 s", self.start, "start"
        )
        require(
            _finite(self.duration) and self.duration > 0,
            "move duration",
            "> 0 s",
            self.duration,
            "duration",
        )
        require(_finite(self.target), "move target", "a finite value", self.target, "target")

    @property
    def end(self) -> float:
        return self.start + self.duration


def check_moves(moves, name: str) -> None:
    """Moves on one axis must come one after another, without overlapping."""
    for a, b in zip(moves, moves[1:], strict=False):
        require(
            b.start >= a.end - 1e-12,
            f"{name} moves",
            f"in time order without overlap (a move starting at {b.start:g} s begins "
            f"before the previous one ends at {a.end:g} s)",
            b.start,
            name,
        )


def profile_trajectory(initial: float, moves=()) -> PiecewisePolynomial:
    """The axis's command as a piecewise polynomial: constant segments between the moves, each
    move's quintic (interpolated exactly through six of its points), held after the last.
    Starts at t = 0."""
    moves = tuple(moves)
    check_moves(moves, "operator")
    value, t = float(initial), 0.0
    traj = None

    def append(piece):
        nonlocal traj
        if traj is None:
            traj = piece
        else:
            traj.ConcatenateInTime(piece)

    for move in moves:
        if move.start > t:
            append(PiecewisePolynomial.ZeroOrderHold([t, move.start], np.full((1, 2), value)))
        times = np.linspace(move.start, move.end, 6)
        samples = [s_curve(ti, move.start, move.duration, value, move.target)[0] for ti in times]
        samples[0], samples[-1] = value, move.target
        append(
            PiecewisePolynomial.LagrangeInterpolatingPolynomial(
                times, np.array(samples).reshape(1, -1)
            )
        )
        value, t = move.target, move.end
    append(PiecewisePolynomial.ZeroOrderHold([t, t + 1e9], np.full((1, 2), value)))
    return traj


def AddOperatorProfile(builder: DiagramBuilder, name: str, initial: float, moves=()):
    """A ``TrajectorySource`` of ``profile_trajectory(initial, moves)`` with its first two
    derivatives: the output port gives [value, rate, acceleration]."""
    source = builder.AddNamedSystem(
        name, TrajectorySource(profile_trajectory(initial, moves), output_derivative_order=2)
    )
    return source.get_output_port()
