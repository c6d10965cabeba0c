"""A scenario's crane in three dimensions (``files.scenario`` builds the rest): the preset crane
slewing, its drives' limits, its slew law and its operator's moves, from the file's ``crane3d``
section; ``build_crane3d`` is shared with the study files.
"""

import dataclasses
import math
import types

from cranedrake import params
from cranedrake.builders.crane3d import OperatorCommands
from cranedrake.builders.operator import Move
from cranedrake.files.scenario_schema import (
    Crane3dSpec,
    OperatorSpec,
    ScenarioError,
    WindSpec,
    _section,
)
from cranedrake.params.wind import CargoDrag, Wind, container_drag
from cranedrake.seas.ship_motion import STARBOARD
from cranedrake.seas.wind import wind_components
from cranedrake.units import deg

#: The one slew convention of scenario and study files (``slew_deg``): the boom's direction
#: from the bow toward starboard [deg], as the seas' headings are counted (MSS): 0 over the
#: bow, 90 over the starboard side (the default), 180 over the stern. Inside, the 3-D crane's
#: angle (``params.Crane3d.slew_angle``) is the thesis crane's, from outboard (the starboard
#: beam) toward the bow: sigma = 90 deg - slew_deg.
DEFAULT_SLEW_DEG = 90.0


def crane_slew(slew_deg: float, wrap: bool = True) -> float:
    """The 3-D crane's slew angle sigma [rad] of a file's ``slew_deg`` (module constant), in
    (-pi, pi] (``wrap``; a move's target is not wrapped: the way round is the operator's)."""
    sigma = math.radians(90.0 - slew_deg)
    if not wrap:
        return sigma
    sigma = math.remainder(sigma, 2 * math.pi)
    return math.pi if sigma <= -math.pi else sigma


def old_slew_note(key: str, value: float) -> str:
    """The note for a file's old from-outboard slew key, read in the one convention."""
    return (
        f"{key}: {value:g} is the old convention (from outboard, + toward the bow), read as "
        f"slew_deg: {90.0 - value:g} (from the bow toward starboard, as studies and seas "
        "count it); write slew_deg to silence this note"
    )


def build_crane3d(
    crane: params.Crane, house_inertia, slew_angle: float, limits_spec, where: str
) -> params.Crane3d:
    """The ``Crane3d`` of a planar crane slewed to ``slew_angle`` [rad], with its house's
    inertia (None: the T-ACS preset's) and the limits of a ``LimitsSpec`` (None keys: the
    preset's); errors name the keys under ``where``."""
    house = params.crane3d.TACS_HOUSE_INERTIA if house_inertia is None else house_inertia
    given = types.SimpleNamespace(
        house_inertia_kg_m2=house_inertia, slew_angle_deg=math.degrees(slew_angle)
    )
    with _section(
        where, given, {"house_inertia": "house_inertia_kg_m2", "slew_angle": "slew_angle_deg"}
    ):
        slewing = params.slewing(crane, house, slew_angle)
    limits = slewing.limits
    if limits_spec is not None:
        lim = limits_spec
        keys = {
            "luff_rate": "luff_rate_rad_s",
            "luff_torque": "luff_torque_Nm",
            "slew_rate": "slew_rate_rad_s",
            "slew_torque": "slew_torque_Nm",
        }
        with _section(f"{where}.limits", lim, keys):
            limits = (
                params.ActuatorLimits()
                if lim.unlimited
                else params.ActuatorLimits(
                    **{
                        f: getattr(limits, f) if getattr(lim, k) is None else getattr(lim, k)
                        for f, k in keys.items()
                    }
                )
            )
    return params.Crane3d(slewing.crane, slewing.slew, limits, slewing.slew_angle)


def build_wind(spec: WindSpec, sea, where: str) -> tuple:
    """(CargoDrag, Wind) of a ``wind`` section at ``where`` (a scenario's or a study's): the
    thesis's container's drag (``params.wind.container_drag``) unless the file gives its
    areas, and the wind; ``sea`` (a ``seas.SeaState`` or None) lends its heading and seed to
    the keys left null (a wind sea's wind; a study's lanes take each heading's own)."""
    heading = spec.heading_deg
    if heading is None:
        heading = math.degrees(sea.heading) if sea is not None else math.degrees(Wind.heading)
    seed = spec.seed if spec.seed is not None else (sea.seed if sea is not None else 0)
    keys = {
        "mean_speed": "mean_speed_m_s",
        "heading": "heading_deg",
        "height": "height_m",
        "spectrum": "spectrum",
        "components": "components",
        "seed": "seed",
        "drag_coefficient": "drag_coefficient",
        "area_radial": "drag_areas_m2",
        "area_tangential": "drag_areas_m2",
        "area_vertical": "drag_areas_m2",
    }
    with _section(where, spec, keys):
        wind = Wind(
            spec.mean_speed_m_s,
            math.radians(heading),
            spec.height_m,
            spec.spectrum,
            spec.components,
            seed,
        )
        if spec.drag_areas_m2 is None:
            drag = container_drag(drag_coefficient=spec.drag_coefficient)
        else:
            areas = spec.drag_areas_m2
            if len(areas) != 3:
                raise ScenarioError(
                    f"{where}.drag_areas_m2: expected three numbers [radial, tangential, "
                    f"vertical] (C_D A, m^2); got {len(areas)}"
                )
            drag = CargoDrag(*(float(a) for a in areas))
    return drag, wind


def _crane3d(
    spec: Crane3dSpec, crane: params.Crane, feedback, slew_deg: float, notes: list, sea=None
):
    """(Crane3d, SwingFeedback or None, OperatorCommands, phi0, WindComponents or None) of a
    ``crane3d`` section, the boom slewed to ``slew_deg`` (the file's convention,
    ``DEFAULT_SLEW_DEG``), in the wind of its ``wind`` section (``build_wind``; ``sea`` the
    scenario's sea state or None); a note for each old from-outboard key appended to
    ``notes``."""
    crane3d = build_crane3d(
        crane, spec.house_inertia_kg_m2, crane_slew(slew_deg), spec.limits, "crane3d"
    )
    wind = None
    if spec.wind is not None:
        drag, air = build_wind(spec.wind, sea, "crane3d.wind")
        crane3d = dataclasses.replace(crane3d, drag=drag)
        # in the frame of the 3-D crane's motion: over the starboard side
        wind = wind_components(air, STARBOARD)
    slew_law = None
    if spec.slew_controller is not None:
        period = feedback.sample_period if feedback else params.DelayedFeedback.sample_period
        with _section(
            "crane3d.slew_controller", spec.slew_controller, {"gain": "gain", "delay": "delay_s"}
        ):
            slew_law = params.DelayedFeedback(  # one law: the luff's cancellation
                spec.slew_controller.gain,
                spec.slew_controller.delay_s,
                period,
                feedback.cancellation if feedback else 1.0,
                feedback.cancel_translation if feedback else False,
            )
    swing = (
        None if feedback is None and slew_law is None else params.SwingFeedback(feedback, slew_law)
    )
    op = spec.operator or OperatorSpec()
    moves = {}
    for axis, key, convert in (
        ("slew", "slew_deg", lambda v: crane_slew(v, wrap=False)),
        ("luff", "radius_m", float),
        ("hoist", "cable_length_m", float),
    ):
        out = []
        for i, m in enumerate(getattr(op, axis)):
            where = f"crane3d.operator.{axis}[{i}]"
            if axis == "slew" and m.target_deg is not None:
                if m.slew_deg is not None:
                    raise ScenarioError(
                        f"{where}: give slew_deg (from the bow) or the old target_deg (from "
                        "outboard), not both"
                    )
                notes.append(old_slew_note(f"{where}.target_deg", m.target_deg))
                m = dataclasses.replace(m, slew_deg=90.0 - m.target_deg)
            if getattr(m, key) is None:
                raise ScenarioError(f"{where}.{key}: missing; a {axis} move needs {key}")
            with _section(where, m, {"start": "start_s", "duration": "duration_s", "target": key}):
                out.append(Move(m.start_s, m.duration_s, convert(getattr(m, key))))
        moves[axis] = tuple(out)
    with _section("crane3d.operator", op, {"slew": "slew", "luff": "luff", "hoist": "hoist"}):
        commands = OperatorCommands(**moves)
        commands.luff_moves(crane.boom.length)
        commands.check_hoist(crane.cargo.cable_length)
    return crane3d, swing, commands, deg(spec.initial_out_of_plane_angle_deg), wind
