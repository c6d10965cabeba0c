"""Measured ship motion played back: a CSV time series as a smooth Drake ``TrajectorySource``.

The file (``load_motion_csv``):

    # axes: ship          (ship: MSS axes, x forward, y starboard, z down, roll positive
    #                      starboard down; crane: the crane's plane, x outboard, y up, roll
    #                      positive lifting the boom's side)
    t [s],roll [deg],pitch [deg],heave [m],sway [m]
    0.00,0.12,-0.03,0.010,0.002
    ...

A column ``t`` and any of ``surge``, ``sway``, ``heave``, ``roll``, ``pitch``, ``yaw``, each with
its unit in brackets (m, cm, mm, ft for translations; rad, deg for rotations); degrees of
freedom not given are zero. The motion is that of the point the crane model moves its pivot
from (the ship's centre line at the crane's station, ``ship_motion.planar_crane_motion``).
Time starts at the first row; steps must be strictly increasing, without gaps (a step over
``MAX_GAP`` times the median step) and without NaN; each mistake names its line.

``AddMeasuredMotion`` plays it back through a C2 cubic spline (Drake's
``PiecewisePolynomial.CubicWithContinuousSecondDerivatives``) in a ``TrajectorySource`` whose
value, first and second derivative become the [value, rate, acceleration] of each degree of
freedom, on the same ports as the other ship sources (``ShipMotionPorts``).
"""

from __future__ import annotations

import csv
import io
import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import Demultiplexer, MatrixGain, TrajectorySource
from pydrake.trajectories import PiecewisePolynomial

from cranedrake.files.user_text import read_user_text
from cranedrake.files.yaml_strict import MAX_FILE_BYTES
from cranedrake.seas.rao import DOFS
from cranedrake.seas.ship_motion import ShipMotionPorts, to_crane_plane

#: A time step more than this many times the median step is a gap in the record.
MAX_GAP = 5.0
#: The most samples a record may hold (the spline's memory grows with them: at 10 Hz, 5.5 h).
MAX_ROWS = 200_000
#: The physical ranges of a ship's measured motion (ASSUMPTION: beyond them a record is in
#: the wrong unit, or not of a ship a crane works on): roll and pitch within 45 deg, every
#: translation within 100 m of its start, and the translations' accelerations (their second
#: differences, what the playback's spline feeds the crane) within 2 g.
MAX_ANGLE_DEG = 45.0
MAX_TRANSLATION_M = 100.0
MAX_ACCELERATION_G = 2.0
_UNITS = {"m": 1.0, "cm": 0.01, "mm": 0.001, "ft": 0.3048, "rad": 1.0, "deg": math.pi / 180}
_ANGLES = ("roll", "pitch", "yaw")


@dataclass(frozen=True)
class MeasuredMotion:
    """A measured motion in the crane's plane convention: times ``t`` [s] from 0 and the
    values (6, n) in the order of ``DOFS``, SI units."""

    t: np.ndarray
    values: np.ndarray
    source: str = ""

    @property
    def duration(self) -> float:
        return float(self.t[-1])


def load_motion_csv(path) -> MeasuredMotion:
    """Read a measured-motion file (module docstring); errors name the line or column."""
    path = Path(path)
    lines = read_user_text(path, 64 * MAX_FILE_BYTES, "motion record").splitlines()
    axes, start = None, 0
    for n, line in enumerate(lines):
        if not line.startswith("#"):
            start = n
            break
        m = re.match(r"#\s*axes\s*:\s*(\w+)", line)
        if m:
            axes = m.group(1)
    if axes not in ("ship", "crane"):
        raise ValueError(
            f"{path}: header '# axes: ship' or '# axes: crane' missing (which "
            "axes and signs the motion is in)"
        )
    reader = csv.reader(io.StringIO("\n".join(lines[start:])))
    header = next(reader, None) or []
    columns = []
    for k, name in enumerate(header):
        m = re.fullmatch(r"\s*(\w+)\s*\[\s*([\w]+)\s*\]\s*", name)
        if not m:
            raise ValueError(
                f"{path}: line {start + 1}: column {k + 1} '{name}' needs a unit in "
                "brackets, e.g. 'roll [deg]' or 't [s]'"
            )
        dof, unit = m.groups()
        if dof == "t":
            if unit != "s":
                raise ValueError(f"{path}: line {start + 1}: time must be in s; got '{unit}'")
        elif dof not in DOFS:
            raise ValueError(
                f"{path}: line {start + 1}: unknown column '{dof}'; allowed: t, {', '.join(DOFS)}"
            )
        elif unit not in _UNITS or (unit in ("rad", "deg")) != (dof in _ANGLES):
            kinds = "rad, deg" if dof in _ANGLES else "m, cm, mm, ft"
            raise ValueError(f"{path}: line {start + 1}: unit '{unit}' for {dof}; allowed: {kinds}")
        columns.append((dof, unit))
    names = [c[0] for c in columns]
    if "t" not in names or len(set(names)) != len(names):
        raise ValueError(
            f"{path}: line {start + 1}: the columns must include 't' once and each "
            "degree of freedom at most once"
        )
    rows = []
    for r, row in enumerate(reader, start=start + 2):
        if not row or all(not c.strip() for c in row):
            continue
        if len(row) != len(columns):
            raise ValueError(f"{path}: line {r}: expected {len(columns)} fields; got {len(row)}")
        try:
            values = [float(c) for c in row]
        except ValueError:
            raise ValueError(f"{path}: line {r}: not a number in {row}") from None
        if not all(math.isfinite(v) for v in values):
            raise ValueError(f"{path}: line {r}: NaN or infinite value in {row}")
        rows.append((r, values))
    if len(rows) < 4:
        raise ValueError(f"{path}: at least 4 rows are needed; got {len(rows)}")
    if len(rows) > MAX_ROWS:
        raise ValueError(
            f"{path}: {len(rows)} samples, over the {MAX_ROWS} a record may hold: resample it "
            "to a coarser step (10 Hz resolves every ship motion) or cut it"
        )
    data = np.array([v for _, v in rows])
    t = data[:, names.index("t")]
    steps = np.diff(t)
    bad = np.nonzero(steps <= 0)[0]
    if bad.size:
        raise ValueError(
            f"{path}: line {rows[bad[0] + 1][0]}: time {t[bad[0] + 1]:g} s does not "
            f"increase (previous {t[bad[0]]:g} s)"
        )
    gap = np.nonzero(steps > MAX_GAP * np.median(steps))[0]
    if gap.size:
        raise ValueError(
            f"{path}: line {rows[gap[0] + 1][0]}: a gap of {steps[gap[0]]:g} s after "
            f"t = {t[gap[0]]:g} s (the median step is {np.median(steps):g} s)"
        )
    values = np.zeros((6, t.size))
    for k, (dof, unit) in enumerate(columns):
        if dof != "t":
            values[DOFS.index(dof)] = data[:, k] * _UNITS[unit]
    _check_physical(path, t, values, [r for r, _ in rows])
    if axes == "ship":  # to the crane's plane over the starboard side
        values = to_crane_plane(values)
    return MeasuredMotion(t=t - t[0], values=values, source=str(path))


def _check_physical(path, t, values, lines) -> None:
    """The record's motion within a ship's (``MAX_ANGLE_DEG``, ``MAX_TRANSLATION_M``,
    ``MAX_ACCELERATION_G``); the first sample beyond named by its line."""
    for dof in ("roll", "pitch"):
        v = values[DOFS.index(dof)]
        bad = np.nonzero(np.abs(v) > math.radians(MAX_ANGLE_DEG))[0]
        if bad.size:
            raise ValueError(
                f"{path}: line {lines[bad[0]]}: {dof} {math.degrees(v[bad[0]]):.4g} deg, beyond "
                f"the {MAX_ANGLE_DEG:g} deg of a ship a crane works on (is the unit right?)"
            )
    dt = np.diff(t)
    for dof in ("surge", "sway", "heave"):
        v = values[DOFS.index(dof)]
        bad = np.nonzero(np.abs(v - v[0]) > MAX_TRANSLATION_M)[0]
        if bad.size:
            raise ValueError(
                f"{path}: line {lines[bad[0]]}: {dof} {v[bad[0]]:.4g} m, more than "
                f"{MAX_TRANSLATION_M:g} m from its start (is the unit right?)"
            )
        # the second difference on an uneven grid: 2 (v' forward - v' backward) / (h1 + h2)
        slope = np.diff(v) / dt
        accel = 2.0 * np.diff(slope) / (dt[1:] + dt[:-1])
        bad = np.nonzero(np.abs(accel) > MAX_ACCELERATION_G * 9.80665)[0]
        if bad.size:
            a = accel[bad[0]]
            raise ValueError(
                f"{path}: line {lines[bad[0] + 1]}: {dof} accelerates at {a:.4g} m/s^2 "
                f"({a / 9.80665:.3g} g), beyond {MAX_ACCELERATION_G:g} g: the record is in the "
                "wrong unit or too noisy for its step (smooth or resample it)"
            )


def AddMeasuredMotion(
    builder: DiagramBuilder, motion: MeasuredMotion, name: str = "ship_motion"
) -> ShipMotionPorts:
    """Play ``motion`` back through a C2 spline (module docstring)."""
    spline = PiecewisePolynomial.CubicWithContinuousSecondDerivatives(  # not-a-knot ends
        motion.t, motion.values, False
    )
    source = builder.AddNamedSystem(
        f"{name}_playback", TrajectorySource(spline, output_derivative_order=2)
    )
    gain = np.zeros((18, 18))
    for d in range(6):
        for k in range(3):
            gain[3 * d + k, 6 * k + d] = 1.0
    order = builder.AddNamedSystem(f"{name}_dofs", MatrixGain(gain))
    builder.Connect(source.get_output_port(), order.get_input_port())
    split = builder.AddNamedSystem(name, Demultiplexer([3] * 6))
    builder.Connect(order.get_output_port(), split.get_input_port())
    return ShipMotionPorts(*(split.get_output_port(d) for d in range(6)))
