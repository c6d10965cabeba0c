"""The 3-D crane's parts (``builders.crane3d`` wires them): a drive with its rate limiter, its
PID and, with a torque limit, the saturated PID with back-calculation anti-windup
(``AddDrive``); where the cargo is against the boom (``Crane3dStrikeGeometry``); the distance
to a segment; and the checks made after a run (``saturation_times``,
``min_boom_clearance_3d``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from pydrake.systems.controllers import PidController
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import (
    Integrator,
    MatrixGain,
    Multiplexer,
    Saturation,
)

from cranedrake.files.record import RunRecord
from cranedrake.params import PidGains
from cranedrake.params.crane3d import Crane3d
from cranedrake.physics.frames3d import ship_frame, ship_point
from cranedrake.physics.kinematics import boom_clearance
from cranedrake.physics.kinematics3d import pivot_offset, strike_geometry
from cranedrake.systems.crane3d_plant import SHIP_PORTS, float_kernel
from cranedrake.systems.rate_limiter import PriorityRateLimiter


@dataclass
class DrivePorts:
    """One drive's parts (``AddDrive``)."""

    pid: object
    limiter: object | None  # the rate limiter's Integrator (state: the limited reference)
    demand: object  # output port [rate demand, torque demand] (before the saturations)
    priority: object | None = None  # the saturation-aware limiter (systems.rate_limiter)
    desired: object = None  # output port [r, r']: what the PID follows (the command)


def AddDrive(
    builder: DiagramBuilder,
    name: str,
    gains: PidGains,
    rate_limit: float,
    torque_limit: float,
    rate_gain: float,
    reference_port,
    state_port,
    torque_port,
    feedback_reference_port=None,
) -> DrivePorts:
    """A servo: ``reference_port`` [x, x', x''] through a rate limiter (when ``rate_limit`` is
    finite: r' = sat(x' + rate_gain (x - r), +-rate_limit), so that r = x while the limit is
    not reached), a PID on [r, r'] against ``state_port`` [x, x'] into ``torque_port``: Drake's
    ``PidController`` without a torque limit, else the same PID with a ``Saturation`` of
    +-``torque_limit`` and anti-windup (``_AddAntiWindupPid``). With
    ``feedback_reference_port`` (the law's feedback part, at w = 0) and a finite rate limit,
    the saturation-aware limiter instead (``systems.PriorityRateLimiter``): the cancellation
    gives way first."""
    priority = None
    if math.isfinite(rate_limit) and feedback_reference_port is not None:
        priority = builder.AddNamedSystem(
            f"{name}_priority_limiter", PriorityRateLimiter(rate_limit, rate_gain)
        )
        builder.Connect(feedback_reference_port, priority.feedback_input)
        builder.Connect(reference_port, priority.reference_input)
        limiter = None
        desired_port, rate_port = priority.desired_output, priority.rate_demand_output
    elif math.isfinite(rate_limit):
        mix = builder.AddNamedSystem(f"{name}_limiter_input", Multiplexer([3, 1]))
        demand = builder.AddNamedSystem(
            f"{name}_rate_demand", MatrixGain(np.array([[rate_gain, 1.0, 0.0, -rate_gain]]))
        )
        clip = builder.AddNamedSystem(f"{name}_rate_limit", Saturation([-rate_limit], [rate_limit]))
        limiter = builder.AddNamedSystem(f"{name}_limited_reference", Integrator(1))
        desired = builder.AddNamedSystem(f"{name}_desired_state", Multiplexer([1, 1]))
        builder.Connect(reference_port, mix.get_input_port(0))
        builder.Connect(limiter.get_output_port(), mix.get_input_port(1))
        builder.Connect(mix.get_output_port(), demand.get_input_port())
        builder.Connect(demand.get_output_port(), clip.get_input_port())
        builder.Connect(clip.get_output_port(), limiter.get_input_port())
        builder.Connect(limiter.get_output_port(), desired.get_input_port(0))
        builder.Connect(clip.get_output_port(), desired.get_input_port(1))
        desired_port, rate_port = desired.get_output_port(), demand.get_output_port()
    else:
        limiter = None
        select = builder.AddNamedSystem(f"{name}_desired_state", MatrixGain(np.eye(2, 3)))
        builder.Connect(reference_port, select.get_input_port())
        rate = builder.AddNamedSystem(
            f"{name}_rate_demand", MatrixGain(np.array([[0.0, 1.0, 0.0]]))
        )
        builder.Connect(reference_port, rate.get_input_port())
        desired_port, rate_port = select.get_output_port(), rate.get_output_port()
    if not math.isfinite(torque_limit):
        pid = builder.AddNamedSystem(
            f"{name}_pid",
            PidController(
                kp=np.array([gains.kp]), ki=np.array([gains.ki]), kd=np.array([gains.kd])
            ),
        )
        builder.Connect(desired_port, pid.get_input_port_desired_state())
        builder.Connect(state_port, pid.get_input_port_estimated_state())
        demand_port = pid.get_output_port_control()
        builder.Connect(demand_port, torque_port)
    else:
        pid, demand_port = _AddAntiWindupPid(
            builder, name, gains, torque_limit, desired_port, state_port, torque_port
        )
    demands = builder.AddNamedSystem(f"{name}_demands", Multiplexer([1, 1]))
    builder.Connect(rate_port, demands.get_input_port(0))
    builder.Connect(demand_port, demands.get_input_port(1))
    return DrivePorts(
        pid=pid,
        limiter=limiter,
        demand=demands.get_output_port(),
        priority=priority,
        desired=desired_port,
    )


def anti_windup_gain(gains: PidGains) -> float:
    """The back-calculation gain 1 / (ki T_t), T_t = sqrt(kd / ki), of ``_AddAntiWindupPid``
    (0 without an integral term)."""
    if gains.ki == 0:
        return 0.0
    return 1.0 / (gains.ki * math.sqrt(max(gains.kd, 1e-300) / gains.ki))


def _AddAntiWindupPid(
    builder, name, gains: PidGains, torque_limit, desired_port, state_port, torque_port
):
    """The PID of Drake's ``PidController`` (u = kp e + ki z + kd e', z' = e), with its torque
    saturated at +-``torque_limit`` and back-calculation anti-windup, z' = e + (u_sat - u) /
    (ki T_t), T_t = sqrt(T_i T_d) = sqrt(kd / ki) (the usual choice; sqrt(3) / p for the
    presets' triple pole p), so that the integrator does not wind up while the torque is at
    its limit. Returns (the integrator, whose state is z as the PidController's, the demand
    port u)."""
    both = builder.AddNamedSystem(f"{name}_pid_input", Multiplexer([2, 2]))
    builder.Connect(desired_port, both.get_input_port(0))
    builder.Connect(state_port, both.get_input_port(1))
    integral = builder.AddNamedSystem(f"{name}_pid", Integrator(1))
    law = builder.AddNamedSystem(f"{name}_pid_law", Multiplexer([4, 1]))
    builder.Connect(both.get_output_port(), law.get_input_port(0))
    builder.Connect(integral.get_output_port(), law.get_input_port(1))
    u = builder.AddNamedSystem(
        f"{name}_pid_output",
        MatrixGain(np.array([[gains.kp, gains.kd, -gains.kp, -gains.kd, gains.ki]])),
    )
    builder.Connect(law.get_output_port(), u.get_input_port())
    clip = builder.AddNamedSystem(
        f"{name}_torque_limit", Saturation([-torque_limit], [torque_limit])
    )
    builder.Connect(u.get_output_port(), clip.get_input_port())
    builder.Connect(clip.get_output_port(), torque_port)
    # z' = e + (u_sat - u) / (ki T_t), from [r, r', x, x', z], u and u_sat.
    back = anti_windup_gain(gains)
    feed = builder.AddNamedSystem(f"{name}_pid_integrand_input", Multiplexer([5, 1, 1]))
    builder.Connect(law.get_output_port(), feed.get_input_port(0))
    builder.Connect(u.get_output_port(), feed.get_input_port(1))
    builder.Connect(clip.get_output_port(), feed.get_input_port(2))
    integrand = builder.AddNamedSystem(
        f"{name}_pid_integrand", MatrixGain(np.array([[1.0, 0.0, -1.0, 0.0, 0.0, -back, back]]))
    )
    builder.Connect(feed.get_output_port(), integrand.get_input_port())
    builder.Connect(integrand.get_output_port(), integral.get_input_port())
    return integral, u.get_output_port()


@dataclass
class Crane3dStrikeGeometry:
    """Where the 3-D crane's cargo is against its boom (a ``StrikeMonitor``'s geometry):
    ``kinematics3d.strike_geometry`` on the plant's state, the ship's motion and the hoist."""

    crane: Crane3d
    plant: object
    ship_ports: list
    hoist_port: object
    _kernel: object = field(default=None, init=False, repr=False)

    def __post_init__(self):
        self._kernel = float_kernel("strike_geometry_kernel")  # None without numba

    def __call__(self, root_context, clearance: float = 0.0, at_start: bool = False):
        """(side, distance [m] from the cargo's centre to the boom's centre line)."""
        motion = [
            p.Eval(p.get_system().GetMyContextFromRoot(root_context)) for p in self.ship_ports
        ]
        l = self.hoist_port.Eval(self.hoist_port.get_system().GetMyContextFromRoot(root_context))[0]
        x = (
            self.plant.GetMyContextFromRoot(root_context)
            .get_continuous_state_vector()
            .CopyToVector()
        )
        b = self.crane.crane.boom
        if self._kernel is not None:  # the same function compiled
            args = (l, b.pivot_distance, b.pivot_angle, b.length)
            side, gap = self._kernel(x, np.concatenate(motion), *args)
        else:
            side, gap = strike_geometry(
                x[0], x[1], x[2], x[3], motion, l, b.pivot_distance, b.pivot_angle, b.length
            )
        return float(side), float(gap)

    def start_error(self, root_context, clearance: float) -> str:
        side, gap = self(root_context)
        return (
            f"the initial cable angles put the cargo on, above or within {clearance:g} "
            "m of the boom: a hanging cargo needs the cable below the boom "
            f"(side {side:.3g} > 0, distance {gap:.3g} m)"
        )


def segment_distance(point, a, b):
    """Distance from ``point`` to the segment from ``a`` to ``b`` (3-tuples, or 3-tuples of
    arrays): ``kinematics.boom_clearance`` in three dimensions."""
    return boom_clearance(point[0], point[1], a[0], a[1], b[0], b[1], point[2], a[2], b[2])


def saturation_times(run: RunRecord, crane: Crane3d) -> dict:
    """Per drive, how long [s] the rate demand and the torque demand exceeded their limits
    (the logged samples over the limit, times the log period); and
    ``peak_command_rate_over_limit``, the largest rate either drive's PID was told to follow
    (``<axis>_command_rate``) over its limit (a drive without a rate limit left out)."""
    dt = float(np.median(np.diff(run.t))) if run.t.size > 1 else 0.0
    lim = crane.limits
    out = {}
    for axis in ("slew", "luff"):
        for kind, limit in (
            ("rate", getattr(lim, f"{axis}_rate")),
            ("torque", getattr(lim, f"{axis}_torque")),
        ):
            demand = run[f"{axis}_{kind}_demand"]
            out[f"{axis}_{kind}_saturated_s"] = float(np.count_nonzero(np.abs(demand) > limit) * dt)
    over = [
        float(np.max(np.abs(run[f"{axis}_command_rate"]))) / getattr(lim, f"{axis}_rate")
        for axis in ("slew", "luff")
        if math.isfinite(getattr(lim, f"{axis}_rate")) and run.t.size
    ]
    out["peak_command_rate_over_limit"] = max(over, default=0.0)
    return out


def min_boom_clearance_3d(run: RunRecord, crane: Crane3d) -> float:
    """The smallest distance [m] from the cargo's centre to the boom's centre line over the
    run's samples (from the logged tip, cargo and ship motion)."""
    b = crane.crane.boom
    motion = {n: (run[n], run[f"{n}_rate"], run[f"{n}_acceleration"]) for n in SHIP_PORTS}
    ship = ship_frame(
        motion["roll"],
        motion["pitch"],
        motion["yaw"],
        motion["surge"],
        motion["sway"],
        motion["heave"],
    )
    pivot = ship_point(ship, pivot_offset(b.pivot_distance, b.pivot_angle))[0]
    d = segment_distance(
        (run.cargo_x, run.cargo_y, run.cargo_z), pivot, (run.tip_x, run.tip_y, run.tip_z)
    )
    return float(np.min(d))
