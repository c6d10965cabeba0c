"""What the 3-D lanes start from (``lanes.crane3d`` is their kernel): a lane (``Lane3d``) and the
kernel's arrays for a batch of them, each lane's start as ``Crane3dDiagram.initial_context``
makes it (``prepare``; a lane's stationary start, ``lanes.stationary``, replaces it).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from cranedrake.builders.crane3d_parts import anti_windup_gain
from cranedrake.lanes.stepping import (
    SENSED,
    check_one_sample_period,
    motion_arrays,
    ring_start,
    sensed,
)
from cranedrake.params._checks import require
from cranedrake.params.crane3d import Crane3d, SwingFeedback
from cranedrake.params.mru import Mru, mru_numbers
from cranedrake.physics import kinematics3d as k3
from cranedrake.seas.rao import DOFS
from cranedrake.seas.wind import WindComponents
from cranedrake.systems.crane3d_plant import (
    holding_torques_3d,
)

# The ship's degrees of freedom in crane3d_accelerations' order.
_MOTION = tuple(DOFS.index(n) for n in ("surge", "sway", "heave", "roll", "pitch", "yaw"))


@dataclass(frozen=True)
class Lane3d:
    """One scenario of a 3-D batch (module docstring). ``stationary``: start on the stationary
    response to this very motion (``lanes.stationary``) instead of at rest with the cable
    released from (``theta0``, ``phi0``)."""

    crane: Crane3d
    motion: object  # seas.MotionComponents or params.ShipMotion (crane convention)
    feedback: SwingFeedback | None = None
    theta0: float = 0.0
    phi0: float = 0.0
    stationary: bool = False
    mru: Mru | None = None  # the laws read the ship's motion through it (None: exactly)
    wind: WindComponents | None = None  # the air at the cargo (None: still)

    def __post_init__(self):
        require(
            self.wind is None or isinstance(self.wind, WindComponents),
            "lane wind",
            "a seas.wind.WindComponents or None",
            self.wind,
            "wind",
        )
        require(
            not (self.stationary and (self.theta0 != 0.0 or self.phi0 != 0.0)),
            "theta0, phi0",
            "0 for a stationary start (the swing is the sea's)",
            (self.theta0, self.phi0),
            "theta0",
        )


def prepare(lanes, components: int = 0) -> dict:
    """The kernel's arrays for ``lanes`` and each lane's start as
    ``Crane3dDiagram.initial_context`` makes it (module docstring)."""
    lanes = list(lanes)
    require(
        len(lanes) > 0 and all(isinstance(x, Lane3d) for x in lanes),
        "lanes",
        "a non-empty list of Lane3d",
        type(lanes).__name__,
        "lanes",
    )
    periods = set()
    for lane in lanes:
        fb = lane.feedback
        require(
            fb is None or isinstance(fb, SwingFeedback),
            "lane feedback",
            "a params.SwingFeedback or None",
            fb,
            "feedback",
        )
        if fb is not None:
            periods |= {law.sample_period for law in (fb.luff, fb.slew) if law is not None}
    check_one_sample_period(periods)
    n = len(lanes)
    depth = max((max(_delay_steps(lane.feedback)) for lane in lanes), default=0)
    arrays = dict(
        numbers=np.zeros((n, 13)),
        laws=np.zeros((n, 19)),
        gains=np.zeros((n, 8)),
        limits=np.zeros((n, 4)),
        delays=np.zeros((n, 2), dtype=np.int64),
        hoists=np.zeros(n),
        x_init=np.zeros((n, 14)),
        rings=np.zeros((n, 2, depth + 1, 3)),  # the luff's line (theta), the slew's (phi)
        **motion_arrays(lanes, components),
    )
    for i, lane in enumerate(lanes):
        crane, fb = lane.crane, lane.feedback
        require(isinstance(crane, Crane3d), "lane crane", "a params.Crane3d", crane, "crane")
        arrays["numbers"][i] = crane.numbers
        b, c = crane.crane.boom, crane.crane.cargo
        arrays["hoists"][i] = c.cable_length
        lim = crane.limits
        arrays["limits"][i] = (lim.slew_rate, lim.slew_torque, lim.luff_rate, lim.luff_torque)
        for j, pid in enumerate((crane.slew.pid, crane.crane.pid)):
            arrays["gains"][i, 4 * j : 4 * j + 4] = (pid.kp, pid.ki, pid.kd, anti_windup_gain(pid))
        slew_free = fb is not None and fb.slew is not None
        luff_free = fb is not None and fb.luff is not None
        arrays["laws"][i, :8] = (
            fb is not None,
            slew_free,
            luff_free,
            fb.luff.gain if luff_free else 0.0,
            fb.slew.gain if slew_free else 0.0,
            crane.slew_angle,
            b.luff_angle,
            5.0 * c.natural_frequency,
        )
        if fb is not None:
            arrays["laws"][i, 8:11] = (
                fb.cancellation,
                fb.cancel_translation,
                lane.mru is not None,
            )
            if lane.mru is not None:
                arrays["laws"][i, 11:18] = mru_numbers(lane.mru, fb.sample_period)
            arrays["laws"][i, 18] = fb.saturation_aware
        arrays["delays"][i] = steps = _delay_steps(fb)
        for j, value in enumerate((lane.theta0, lane.phi0)):
            ring_start(arrays["rings"][i, j], steps[j], value)
        slew_c, luff_c = (crane.slew_angle, 0.0, 0.0), (b.luff_angle, 0.0, 0.0)
        if fb is None:
            slew_ref, luff_ref = slew_c, luff_c
            feedback_refs = (slew_c, luff_c)
        else:
            # the motion as the laws read it at t_0 (the MRU's stationary reading)
            ev = sensed(lane).evaluate([0.0])[:, :, 0]
            seen = [tuple(ev[SENSED + d]) for d in _MOTION]

            # the law's references and, for the saturation-aware limiters, its feedback's
            # part (w = 0) that they start on
            weights = (fb.cancellation, 0.0 if fb.saturation_aware else fb.cancellation)
            solved = [
                k3.swing_references(
                    k3.law_ship(seen, weight),
                    c.cable_length,
                    slew_c,
                    luff_c,
                    (lane.theta0, 0.0, 0.0),
                    (lane.phi0, 0.0, 0.0),
                    fb.luff.gain if luff_free else 0.0,
                    fb.slew.gain if slew_free else 0.0,
                    slew_free,
                    luff_free,
                    b.pivot_distance,
                    b.pivot_angle,
                    b.length,
                    fb.cancel_translation,
                )[:2]
                for weight in weights
            ]
            (slew_ref, luff_ref), feedback_refs = solved
        holding = holding_torques_3d(crane, slew_ref[0], luff_ref[0], c.cable_length)
        z = [
            float(t) / pid.ki if pid.ki > 0 else 0.0
            for t, pid in zip(holding, (crane.slew.pid, crane.crane.pid), strict=True)
        ]
        arrays["x_init"][i] = (
            slew_ref[0],
            luff_ref[0],
            lane.theta0,
            lane.phi0,
            slew_ref[1],
            luff_ref[1],
            0.0,
            0.0,
            z[0],
            z[1],
            feedback_refs[0][0],  # the rate limiters (the feedback's, when aware)
            feedback_refs[1][0],
            slew_ref[0] - feedback_refs[0][0],  # the cancellation's (aware), else 0
            luff_ref[0] - feedback_refs[1][0],
        )
    arrays["h"] = periods.pop() if periods else None
    return arrays


def _delay_steps(fb) -> tuple:
    """The (luff, slew) delay lines' lengths in samples (0 for a plane without its law)."""
    if fb is None:
        return (0, 0)
    return tuple(0 if law is None else law.delay_steps for law in (fb.luff, fb.slew))
