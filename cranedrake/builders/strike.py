"""Strikes of the cargo on the boom, for every crane: one simulator monitor (``StrikeMonitor``)
that stops a run when the cargo crosses the boom's line or comes within a clearance of it,
with the planar crane's geometry (``PlanarStrikeGeometry``; the 3-D crane's is
``builders.crane3d_parts.Crane3dStrikeGeometry``), the verdict at each step
(``strike_status``), and the smallest clearance over a run's record
(``min_boom_clearance``).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from pydrake.systems.framework import EventStatus

from cranedrake.params import Crane
from cranedrake.physics.kinematics import (
    TipView,
    boom_clearance,
    boom_line_side,
    cargo_position,
    crossing_time,
    pivot_motion,
)


def _eval(port, root_context):
    return port.Eval(port.get_system().GetMyContextFromRoot(root_context))


@dataclass
class PlanarStrikeGeometry:
    """Where the planar crane's cargo is against its boom (a ``StrikeMonitor``'s geometry).

    ``ship`` has the ``roll_output``, ``heave_output`` and ``sway_output`` that move the pivot
    (the ship source, or the platform's deck); ``plant`` is the cargo's system (a
    ``CargoPendulum`` or ``BoomCargoPlant``: theta is read from its state); ``boom``, ``tip``
    and ``cargo`` are the ports of beta (relative to the deck), of the tip's motion and of the
    cargo's position. The side of the line, cos(theta - gamma) (``kinematics.boom_line_side``),
    is cheap; the distance to the boom is only computed when the line is within the clearance
    (l cos(theta - gamma) is the cargo's distance below it)."""

    crane: Crane
    ship: object
    plant: object
    boom: object
    tip: object
    cargo: object

    def _theta(self, root_context) -> float:
        return self.plant.cable_angle(self.plant.GetMyContextFromRoot(root_context))

    def _gamma(self, root_context) -> float:
        return _eval(self.ship.roll_output, root_context)[0] + _eval(self.boom, root_context)[0]

    def __call__(self, root_context, clearance: float, at_start: bool = False):
        """(side, distance [m] from the cargo's centre to the boom's centre line, or inf when
        the line is farther than ``clearance``)."""
        side = float(boom_line_side(self._theta(root_context), self._gamma(root_context)))
        if not (at_start or self.crane.cargo.cable_length * side < clearance):
            return side, np.inf
        b = self.crane.boom
        pivot = pivot_motion(
            _eval(self.ship.roll_output, root_context),
            _eval(self.ship.heave_output, root_context),
            b.pivot_distance,
            b.pivot_angle,
            _eval(self.ship.sway_output, root_context),
        )
        tip = TipView(_eval(self.tip, root_context))
        cargo = _eval(self.cargo, root_context)
        return side, float(boom_clearance(cargo[0], cargo[1], pivot[0], pivot[1], tip.x, tip.y))

    def start_error(self, root_context, clearance: float) -> str:
        theta, gamma = self._theta(root_context), self._gamma(root_context)
        return (
            f"initial cable angle theta0 = {theta:.6g} rad puts the cargo on, above or "
            f"within {clearance:g} m of the boom (the boom at {gamma:.6g} rad from the "
            f"horizontal): a hanging cargo needs theta0 in ({gamma - np.pi / 2:.6g}, "
            f"{gamma + np.pi / 2:.6g}) rad, clear of the boom"
        )


@dataclass
class StrikeMonitor:
    """A simulator monitor that stops the run when the cargo strikes the boom, for every crane:
    when its centre crosses the boom's line (planar; in 3-D the plane of the boom and its
    horizontal normal: the cargo hanging from the tip can reach it only by swinging onto the
    boom, or over the tip), or comes within ``clearance`` [m] of the boom's centre line from
    pivot to tip. ``geometry(root_context, clearance, at_start)`` gives (side, distance):
    ``PlanarStrikeGeometry``, or ``builders.crane3d.Crane3dStrikeGeometry``. After the run
    ``strike_time`` [s] is the strike's time (interpolated between the steps around a
    crossing, ``kinematics.crossing_time``), or None."""

    crane: object
    geometry: object
    plant: object
    clearance: float = 0.0
    strike_time: float | None = field(default=None, init=False)
    _last: tuple | None = field(default=None, init=False, repr=False)

    def check_start(self, root_context) -> None:
        """Refuse a start with the cargo on or above the boom's line, or within the
        clearance of the boom."""
        side, gap = self.geometry(root_context, self.clearance, at_start=True)
        if side <= 0 or gap <= self.clearance:
            raise ValueError(self.geometry.start_error(root_context, self.clearance))

    def __call__(self, root_context):
        t = root_context.get_time()
        side, gap = self.geometry(root_context, self.clearance)
        last, self._last = self._last, (t, side)
        return strike_status(self, t, side, last, side <= 0 or gap < self.clearance)


def strike_status(monitor, t: float, side: float, last, struck: bool):
    """A strike monitor's verdict at time ``t``: go on, or stop with the strike's time in
    ``monitor.strike_time`` (interpolated between the steps around a crossing of the boom's
    line, from the side ``last`` = (t, side) of the previous step)."""
    if not struck:
        return EventStatus.Succeeded()
    if side <= 0 and last is not None and last[1] > 0:  # between the two steps
        t = crossing_time(last[0], t, last[1], side)
    monitor.strike_time = t
    return EventStatus.ReachedTermination(
        monitor.plant, f"the cargo struck the boom at t = {t:.3f} s"
    )


def min_boom_clearance(run, crane: Crane) -> float:
    """The smallest distance [m] from the cargo's centre to the boom's centre line over a
    run's samples (from its record's cable angle, tip and ship motion, eq 5.1)."""
    b = crane.boom
    pivot = pivot_motion(
        (run.roll, run.roll_rate, run.roll_acceleration),
        (run.heave, run.heave_rate, run.heave_acceleration),
        b.pivot_distance,
        b.pivot_angle,
        (run.sway, run.sway_rate, run.sway_acceleration),
    )
    cargo = cargo_position(run.tip_x, run.tip_y, run.theta, crane.cargo.cable_length)
    return float(
        np.min(boom_clearance(cargo[0], cargo[1], pivot[0], pivot[1], run.tip_x, run.tip_y))
    )
