"""A scenario's ``landing`` section (``files.scenario`` builds the rest): the lighter moored
alongside, the container, the hoist and the landing routine, for ``builders.landing``.

The boom tip is where the crane puts it: the crane's station on the centre line (its
``ship.crane_position_m``'s x), the boom's nominal outreach and height at its luff angle
(``params.Boom.nominal_tip_x``, ``nominal_tip_height``), toward ``slew_deg``. The lighter lies
alongside on that side, its side ``gap_m`` from the crane ship's (the crane ship's beam: Table
6.1's 76 ft for the T-ACS), so the landing point is the spot of its deck under the tip. A
tip beyond the lighter's deck, or short of it, is refused: luff to reach it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from cranedrake import params
from cranedrake.builders.landing import LandingScene
from cranedrake.files.scenario_crane3d import build_wind
from cranedrake.files.scenario_motion import rao_table
from cranedrake.files.scenario_schema import LandingSpec, ScenarioError, _section
from cranedrake.params import excerpt
from cranedrake.params.landing import Container, Hoist, LandingRoutine, LandingSwing
from cranedrake.params.wind import CargoDrag, Wind, container_drag
from cranedrake.seas.rao import RaoTable, check_coverage
from cranedrake.seas.waves import SeaState
from cranedrake.units import ft

#: The crane ship's beam: the T-ACS 1's 76 ft (Table 6.1).
TACS_BEAM = ft(76.0)


@dataclass(frozen=True)
class LandingSetup:
    """What one landing needs (``builders.landing.simulate_landing``)."""

    sea: SeaState
    crane_table: RaoTable
    lighter_table: RaoTable
    scene: LandingScene
    container: Container
    hoist: Hoist
    routine: LandingRoutine
    lighter_beam: float = 21.95  # [m], for the animation
    swing: LandingSwing | None = None  # the in-plane swing law on the luff (None: held)
    wind: Wind | None = None  # the wind on the container (None: still air)
    drag: CargoDrag | None = None  # its drag areas (with a wind)
    wind_along_sea: bool = False  # the wind's heading is the sea's (a study turns both)


#: Each parameter dataclass's field and the file's key for it, in each section.
CONTAINER_KEYS = {
    "length": "length_m", "width": "width_m", "height": "height_m", "mass": "mass_kg",
    "corner_stiffness": "corner_stiffness_N_m", "corner_dissipation": "corner_dissipation_s_m",
    "friction": "friction",
}  # fmt: skip
HOIST_KEYS = {
    "ea": "ea_N", "damping_ratio": "damping_ratio", "winch_speed": "winch_speed_m_s",
    "winch_acceleration": "winch_acceleration_m_s2", "winch_gain": "winch_gain_per_s",
}  # fmt: skip
ROUTINE_KEYS = {
    "mode": "mode", "hover_height": "hover_height_m", "descent_speed": "descent_speed_m_s",
    "slack": "slack_m", "period": "period_s", "predictor_period": "predictor_period_s",
    "predictor_order": "predictor_order", "window_s": "window_s",
    "max_wait_s": "max_wait_s", "go_margin": "go_margin_m_s", "lookahead_s": "lookahead_s",
    "lift_off": "lift_off", "dwell_s": "dwell_s", "lift_speed": "lift_speed_m_s",
    "measured_before": "measured_before",
}  # fmt: skip


def _parameters(path: str, spec, cls, keys: dict, **given):
    """``cls`` from a section ``spec``: each field from its file key (``keys``), unless
    ``given``; a range error named by the file's key."""
    values = {field: getattr(spec, key) for field, key in keys.items()}
    with _section(path, spec, keys):
        return cls(**{**values, **given})


def build_landing(
    spec: LandingSpec,
    crane: params.Crane,
    sea: SeaState,
    crane_table: RaoTable,
    station_x: float,
    slew_deg: float,
    folder: Path,
    feedback: params.DelayedFeedback | None = None,
) -> LandingSetup:
    """The ``LandingSetup`` of a scenario's ``landing`` section (module docstring), with the
    controller's law (``feedback``) on the luff of the crane's boom (its ``luff_drive``), or
    the boom held (None)."""
    lighter = spec.lighter
    table = rao_table(lighter.rao, folder)
    with _section("landing.lighter", lighter, {"tp": "rao", "heading": "rao"}):
        check_coverage(table, sea.frequency_band()[0], sea.tp, sea.heading)
    for key, lo, hi in (
        ("beam_m", 1.0, 100.0),
        ("gap_m", 0.0, 50.0),
        ("deck_height_m", -20.0, 30.0),
    ):
        v = getattr(lighter, key)
        if not (math.isfinite(v) and lo <= v <= hi):
            raise ScenarioError(
                f"landing.lighter.{key} = {excerpt(v)}: must be in [{lo:g}, {hi:g}] m"
                + (" (the hulls may not overlap)" if key == "gap_m" else "")
            )
    slew = math.radians(slew_deg)
    side = math.copysign(1.0, math.sin(slew)) if abs(math.sin(slew)) > 0.5 else 0.0
    if side == 0.0:
        raise ScenarioError(
            f"slew_deg = {excerpt(slew_deg)}: a landing needs the boom over a side, where the "
            "lighter lies alongside (slew within 60 deg of 90 or 270)"
        )
    b = crane.boom
    tip = (
        station_x + b.nominal_tip_x * math.cos(slew),
        b.nominal_tip_x * math.sin(slew),
        -b.nominal_tip_height,
    )
    centre_y = side * (0.5 * TACS_BEAM + lighter.gap_m + 0.5 * lighter.beam_m)
    point_y = tip[1] - centre_y
    with_room = 0.5 * lighter.beam_m - 0.5 * spec.container.width_m
    if abs(point_y) > with_room:
        where = "beyond" if abs(tip[1]) > abs(centre_y) else "short of"
        raise ScenarioError(
            f"landing: the boom tip is {where} the lighter's deck: {abs(tip[1]):.3g} m outboard, "
            f"the deck spans {abs(centre_y) - with_room:.3g}-{abs(centre_y) + with_room:.3g} m "
            "(with room for the container); change crane.luff_angle_deg or landing.lighter.gap_m"
        )
    c = spec.container
    mass = crane.cargo.mass if c.mass_kg is None else c.mass_kg
    container = _parameters("landing.container", c, Container, CONTAINER_KEYS, mass=mass)
    hoist = _parameters("landing.hoist", spec.hoist, Hoist, HOIST_KEYS)
    routine = _parameters("landing.routine", spec.routine, LandingRoutine, ROUTINE_KEYS)
    r = spec.routine
    for key, speed in (("descent_speed_m_s", routine.descent_speed),
                       ("lift_speed_m_s", routine.lift_speed)):  # fmt: skip
        if speed > hoist.winch_speed:
            raise ScenarioError(
                f"landing.routine.{key} = {excerpt(getattr(r, key))}: above the winch's "
                f"speed ({hoist.winch_speed:g} m/s, landing.hoist.winch_speed_m_s)"
            )
    lighter_origin = (tip[0], centre_y, 0.0)
    with _section("landing", spec, {"start_height": "start_height_m", "landing_point": "lighter"}):
        scene = LandingScene(
            tip=tip,
            lighter=lighter_origin,
            landing_point=(0.0, point_y, -lighter.deck_height_m),
            start_height=spec.start_height_m,
            slew=slew,
        )
    if routine.mode != "naive" and spec.start_height_m <= routine.hover_height:
        raise ScenarioError(
            f"landing.start_height_m = {excerpt(spec.start_height_m)}: must be above the "
            f"routine's hover height ({routine.hover_height:g} m, "
            "landing.routine.hover_height_m)"
        )
    swing = None
    if feedback is not None:
        drive = spec.luff_drive
        keys = {"luff_rate": "rate_rad_s", "servo_gain": "servo_gain_per_s"}
        with _section("landing.luff_drive", drive, keys):
            swing = LandingSwing(feedback, b.length, b.luff_angle, drive.rate_rad_s,
                                 drive.servo_gain_per_s, spec.scale_delay_with_period)  # fmt: skip
    wind = drag = None
    if spec.wind is not None:
        drag, wind = build_wind(spec.wind, sea, "landing.wind")
        if spec.wind.drag_areas_m2 is None:  # the landing's own container
            with _section("landing.wind", spec.wind, {"drag_coefficient": "drag_coefficient"}):
                drag = container_drag(container, spec.wind.drag_coefficient)
    return LandingSetup(
        sea, crane_table, table, scene, container, hoist, routine, lighter_beam=lighter.beam_m,
        swing=swing, wind=wind, drag=drag,
        wind_along_sea=spec.wind is not None and spec.wind.heading_deg is None,
    )  # fmt: skip
