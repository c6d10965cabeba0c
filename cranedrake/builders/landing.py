"""One landing of the cargo on a lighter, in a realised sea (issue 28): the reduced landing
model (``systems.LandingPlant``) under the crane ship's boom tip, over the lighter's deck, its
winch commanded by the landing routine (``landing.routine``), wired in a DiagramBuilder and
simulated.

The scene (``LandingScene``) is in the crane ship's axes (MSS: x forward, y starboard, z down,
from its centre of gravity): the boom tip's point at the boom's nominal luff, the lighter's
centre of gravity alongside, and the landing point on its deck (its own axes, parallel). The
boom is held there, or luffed by the in-plane swing law (``params.landing.LandingSwing``:
``AddLandingTip``, ``systems.LandingLuff``). Both motions come from
the same wave components (``seas.two_vessels``), taken in the crane's plane slewed toward the
lighter (x outboard, y up: ``seas.ship_motion.planar_crane_motion``).

``simulate_landing`` returns a ``LandingRecord``: the run's history and the landing's
criteria (``landing_metrics``): the touchdown's time, speed and phase (the routine's, at the
first contact), the bounces and re-contacts after it, the rope's peak tension over the static
(the snap load factor, against the dynamic amplification factor of the lifting guidelines), the
time it was slack before touchdown, and EN 13852-1's hoisting speed from the deck's and the
tip's significant vertical velocities (with K_H = 1) against the winch's.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import AffineSystem, LogVectorOutput, MatrixGain, Multiplexer

from cranedrake.builders.parts import fill_delay_line
from cranedrake.landing.routine import (
    PHASES,
    LandingRoutineController,
    record_times,
    routine_numbers,
)
from cranedrake.metrics import significant
from cranedrake.params import require
from cranedrake.params.landing import (
    SWING_OFF,
    Container,
    Hoist,
    LandingRoutine,
    LandingSwing,
    SwingNumbers,
    landing_numbers,
    swing_numbers,
)
from cranedrake.params.wind import CargoDrag, Wind, container_drag
from cranedrake.physics.hoist import dynamic_amplification, required_hoist_speed
from cranedrake.physics.landing import (
    LOAD_GATE,
    luff_reference,
    luff_servo_rate,
    luffed_tip,
    rope_angle,
)
from cranedrake.physics.wind import cargo_air_force
from cranedrake.seas.rao import DOFS, RaoTable
from cranedrake.seas.ship_motion import (
    STARBOARD,
    AddComponentSum,
    MotionComponents,
    motion_at_point,
    planar_crane_motion,
)
from cranedrake.seas.two_vessels import waves_at
from cranedrake.seas.waves import SeaState, WaveComponents, realise
from cranedrake.seas.wind import WindComponents, wind_components
from cranedrake.systems.delayed_feedback import make_cable_delay
from cranedrake.systems.landing_luff import LandingLuff
from cranedrake.systems.landing_plant import LandingPlant
from cranedrake.systems.scheduled_delay import ScheduledDelayLine, steps_at
from cranedrake.units import THESIS_GRAVITY

#: The log's sample period [s].
LOG_PERIOD = 0.02


@dataclass(frozen=True)
class LandingScene:
    """Where things are (module docstring), [m]: the boom ``tip`` (x, y, z) in the crane
    ship's axes; the lighter's centre of gravity ``lighter`` (x, y, z) from the crane ship's;
    the ``landing_point`` (x, y, z) on the lighter's deck, from its centre of gravity; the
    cargo's bottom ``start_height`` above the deck's mean at the start; the crane's ``slew``
    [rad] (from the bow toward starboard)."""

    tip: tuple = (0.0, 35.0, -30.0)
    lighter: tuple = (0.0, 35.0, 0.0)
    landing_point: tuple = (0.0, 0.0, -2.0)
    start_height: float = 8.0
    slew: float = STARBOARD

    def __post_init__(self):
        for name in ("tip", "lighter", "landing_point"):
            v = getattr(self, name)
            require(
                len(v) == 3 and all(math.isfinite(float(x)) for x in v),
                name,
                "(x, y, z) finite [m]",
                v,
            )
        require(
            math.isfinite(self.start_height) and 0.5 <= self.start_height <= 200.0,
            "start_height",
            "in [0.5, 200] m above the deck",
            self.start_height,
        )
        deck = np.add(self.lighter, self.landing_point)
        reach = abs(deck[1] - self.tip[1]) + abs(deck[0] - self.tip[0])
        require(
            reach <= 0.5,
            "landing_point",
            f"under the boom tip (within 0.5 m of ({self.tip[0]:g}, {self.tip[1]:g}) in the "
            "crane ship's plan: the reduced model lowers straight down)",
            tuple(deck[:2]),
        )
        require(
            deck[2] - self.tip[2] >= self.start_height + 1.0,
            "start_height",
            f"at most {deck[2] - self.tip[2] - 1.0:g} m (the tip is "
            f"{deck[2] - self.tip[2]:g} m above the deck; 1 m of rope at least)",
            self.start_height,
        )


@dataclass
class LandingRecord:
    """A landing's history (every ``LOG_PERIOD``) and its criteria (``landing_metrics``)."""

    t: np.ndarray
    state: np.ndarray  # (6, n): x, y, x', y', L, L'
    loads: np.ndarray  # (2, n): the rope's tension, the deck's push [N]
    gap: np.ndarray  # (2, n): the cargo's bottom above the deck, its rate
    phase: np.ndarray  # (n,): index into landing.routine.PHASES
    command: np.ndarray  # (n,): the winch's commanded rate
    tip: np.ndarray | None = None  # (4, n): the boom tip's x, y, x', y' (the crane's plane)
    deck: np.ndarray | None = None  # (3, n): the deck's height, its rate, its horizontal rate
    boom: np.ndarray | None = None  # (3, n): the luff, its rate, the law's reference (swing law)
    metrics: dict = field(default_factory=dict)


def point_motions(sea, crane: RaoTable, lighter: RaoTable, scene: LandingScene):
    """The boom tip's and the landing point's motion in the crane's plane (module docstring)
    in ``sea`` (a ``SeaState``, realised, or its ``WaveComponents``), and the crane ship's roll
    and sway there at its centre of gravity (what the swing law measures): the complex
    amplitudes (6, n) of [tip outboard, tip up, deck outboard, deck up, roll, sway] and the
    frequencies."""
    waves = sea if isinstance(sea, WaveComponents) else realise(sea)
    tip = planar_crane_motion(motion_at_point(waves, crane, scene.tip), scene.slew)
    deck = planar_crane_motion(
        motion_at_point(waves_at(waves, scene.lighter), lighter, scene.landing_point),
        scene.slew,
    )
    ship = planar_crane_motion(motion_at_point(waves, crane, (0.0, 0.0, 0.0)), scene.slew)
    sway, heave, roll = DOFS.index("sway"), DOFS.index("heave"), DOFS.index("roll")
    c = np.vstack(
        [tip.c[sway], tip.c[heave], deck.c[sway], deck.c[heave], ship.c[roll], ship.c[sway]]
    )
    return c, tip.omega


def scene_offsets(scene: LandingScene) -> np.ndarray:
    """The crane plane's nominal places (x outboard, y up = -z): the tip's (x, y) and the
    deck's height under it [m]."""
    return np.array([scene.tip[1], -scene.tip[2], -(scene.lighter[2] + scene.landing_point[2])])


class LandingStart(NamedTuple):
    """``landing_start``'s: the plant's ``state``, the boom's ``luff`` [rad], the tip's height
    above the ship's carrying of it, ``tip_offset`` [m] (zero without the swing law;
    ``relative_before``'s offset), and the rope's angle ``rope_angle`` [rad] (the mean wind's
    deflection; the swing law's delay line is filled with it)."""

    state: np.ndarray
    luff: float
    tip_offset: float
    rope_angle: float = 0.0


def mean_wind_deflection(wind: tuple, p) -> float:
    """The rope's angle [rad] that balances the air's drag in the mean wind ``wind`` = (w_x,
    w_z) on a cargo at rest (``physics.wind.cargo_air_force``, ``planar_derivatives``' own)
    against its weight: atan(F_x / (m g - F_y))."""
    air = cargo_air_force((wind[0], 0.0, wind[1]), (0.0, 0.0, 0.0), 0.0, p.k_r, p.k_t, p.k_v)
    return math.atan2(air[0], p.mass * p.gravity - air[1])


def landing_start(c, omega, scene: LandingScene, container: Container, p,
                  swing: SwingNumbers = SWING_OFF, wind=(0.0, 0.0)):  # fmt: skip
    """The plant's state at t = 0 (``systems.LandingPlant``) and the boom's luff: the cargo
    hanging under the tip, deflected by the mean ``wind`` (w_x, w_z) to its balance
    (``mean_wind_deflection``), its bottom ``start_height`` above the deck, the rope stretched
    by its tension, moving with the tip (a cargo at rest under a moving tip would start with a
    jerk of the rope: a start-up transient no landing has); with the swing law, the boom on
    the law's first reference (its delay line full of the rope's angle), the tip where that
    puts it. ``c``, ``omega``: ``point_motions``'. Returns a ``LandingStart``."""
    tip_x0, tip_y0, deck0 = scene_offsets(scene)
    values, rates = MotionComponents(c, omega).evaluate([0.0])[:, :2, 0].T
    ship_tip = (tip_x0 + values[0], tip_y0 + values[1], rates[0], rates[1])
    y0 = deck0 + values[3] + scene.start_height + 0.5 * container.height
    phi = mean_wind_deflection(wind, p)
    stretch = p.mass * p.gravity / (p.ea * math.cos(phi))  # T / EA, T = m g / cos(phi)

    def rope(tip):  # the paid-out length that hangs the cargo at y0 below ``tip``, leaning phi
        return (tip[1] - y0) / (math.cos(phi) * (1.0 + stretch))

    beta, tip = swing.luff, ship_tip
    if swing.on > 0.5:
        roll, sway = (values[4], rates[4]), (values[5], rates[5])
        for _ in range(3):  # k l sin(phi) moves the tip, and the tip the length: a fixed point
            beta, ref_rate = luff_reference((phi, 0.0), roll, sway, rope(tip), swing)
            rate = luff_servo_rate(beta, beta, ref_rate, swing)
            tip = luffed_tip(ship_tip, roll, beta, rate, swing)
    x0 = tip[0] + (tip[1] - y0) * math.tan(phi)
    state = np.array([x0, y0, tip[2], tip[3], rope(tip), 0.0])
    return LandingStart(state, float(beta), float(tip[1] - ship_tip[1]), float(phi))


def relative_before(c, omega, scene, routine: LandingRoutine, hoist: Hoist, weight: float,
                    offset: float = 0.0):  # fmt: skip
    """The tip's height over the deck, r, at the routine's ``record_times`` before the start
    (``routine.measured_before``), or None; ``c``, ``omega``: ``point_motions``'; ``offset``
    [m]: the tip's height above the ship's carrying of it (ASSUMPTION: with the swing law, the
    boom held before the start where its first reference puts it)."""
    if not routine.measured_before:
        return None
    q = routine_numbers(routine, hoist, weight)
    _, tip_y0, deck0 = scene_offsets(scene)
    values = MotionComponents(c, omega).evaluate(record_times(q))[:, 0, :]  # rows: 6
    return (tip_y0 + offset - deck0) + values[TIP_Y // 3] - values[DECK_Y // 3]


def _rows(n: int, picks) -> np.ndarray:
    """The (len(picks), n) matrix that picks those elements of an n-vector."""
    return np.eye(n)[list(picks)]


def _affine(builder, D, y0):
    """A stateless ``AffineSystem``: y = D u + y0."""
    D = np.asarray(D, dtype=float)
    m, n = D.shape
    return builder.AddSystem(
        AffineSystem(np.zeros((0, 0)), np.zeros((0, n)), np.zeros(0), np.zeros((m, 0)), D,
                     np.asarray(y0, dtype=float))
    )  # fmt: skip


@dataclass
class LandingMotionPorts:
    """``AddLandingMotion``'s output ports: ``sums`` (the six rows' value, rate and
    acceleration, 18), the boom ``tip`` [x, y, x', y'] as the ship carries it, the ``deck``
    under the cargo [y_D, y_D', x_D'], the tip's height over it, ``relative`` [r, r'], and
    what the swing law reads, ``ship`` (``systems.landing_luff.SHIP``), in the crane's
    plane."""

    sums: object
    tip: object
    deck: object
    relative: object
    ship: object


#: The rows of ``AddLandingMotion``'s sums: tip x (0, its rate 1, acceleration 2), tip y
#: (3, 4, 5), deck x (6, 7, 8), deck y (9, 10, 11), the crane ship's roll (12, 13, 14) and
#: sway (15, 16, 17).
TIP_X, TIP_Y, DECK_X, DECK_Y, ROLL, SWAY = 0, 3, 6, 9, 12, 15
SUMS = 18


def AddLandingMotion(builder, c, omega, scene: LandingScene) -> LandingMotionPorts:
    """The boom tip's and the landing point's motion (``point_motions``' ``c``, ``omega``)
    as Drake primitives (``AddComponentSum``, stateless ``AffineSystem``s), placed at the
    scene's nominal places (``scene_offsets``)."""
    sums = AddComponentSum(builder, c, omega, "landing_motion")
    *tip0, deck0 = scene_offsets(scene)
    tip = _affine(builder, _rows(SUMS, [TIP_X, TIP_Y, TIP_X + 1, TIP_Y + 1]),
                  [tip0[0], tip0[1], 0.0, 0.0])  # fmt: skip
    deck = _affine(builder, _rows(SUMS, [DECK_Y, DECK_Y + 1, DECK_X + 1]), [deck0, 0.0, 0.0])
    relative = _affine(
        builder, _rows(SUMS, [TIP_Y, TIP_Y + 1]) - _rows(SUMS, [DECK_Y, DECK_Y + 1]),
        [tip0[1] - deck0, 0.0],
    )  # fmt: skip
    ship = _affine(
        builder,
        _rows(SUMS, [TIP_X, TIP_Y, TIP_X + 1, TIP_Y + 1, ROLL, ROLL + 1, SWAY, SWAY + 1]),
        [tip0[0], tip0[1], 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    )
    for system in (tip, deck, relative, ship):
        builder.Connect(sums, system.get_input_port())
    return LandingMotionPorts(
        sums, tip.get_output_port(), deck.get_output_port(), relative.get_output_port(),
        ship.get_output_port(),
    )  # fmt: skip


@dataclass
class LandingTip:
    """``AddLandingTip``'s ports: the boom ``tip`` [x, y, x', y'] the plant hangs from, the
    ``relative`` [r, r'] height of it over the deck, and (with the swing law) the ``luff``
    system (``systems.LandingLuff``) and its ``boom`` port [beta, beta', beta_r]; None
    without."""

    tip: object
    relative: object
    luff: object = None
    boom: object = None
    delay: object = None


def halfway_length(scene: LandingScene, container: Container) -> float:
    """The rope's length [m] with the cargo halfway down from its start to the deck (the
    nominal places, the rope unstretched): where the advice judges a landing's delay, and
    where a scaled delay is the law's (``LandingSwing.scale_delay``)."""
    _, tip_y, deck_y = scene_offsets(scene)
    return float(tip_y - deck_y - 0.5 * container.height - 0.5 * scene.start_height)


def delay_capacity(swing: LandingSwing, scene: LandingScene, container: Container) -> int:
    """The samples a landing's delay line holds: tau / h, or with a scaled delay its length at
    twice the tip's height over the deck (no rope in the scene is longer)."""
    n = swing.feedback.delay_steps
    if not swing.scale_delay:
        return n
    _, tip_y, deck_y = scene_offsets(scene)
    return int(steps_at(2.0 * (tip_y - deck_y), halfway_length(scene, container), n, 10**9))


def landing_swing_numbers(swing: LandingSwing | None, scene: LandingScene,
                          container: Container) -> SwingNumbers:  # fmt: skip
    """``params.landing.swing_numbers`` for the scene's tip (``scene_offsets``), its
    ``halfway_length`` and the load cell's gate at ``LOAD_GATE`` of the container's weight."""
    tip0 = scene_offsets(scene)
    gate = LOAD_GATE * container.mass * THESIS_GRAVITY
    return swing_numbers(swing, tip0[0], tip0[1], halfway_length(scene, container), gate)


def AddLandingTip(builder, motion: LandingMotionPorts, plant_state, plant_loads,
                  swing: LandingSwing | None, scene: LandingScene,
                  container: Container) -> LandingTip:  # fmt: skip
    """The boom tip of a landing: the ship's carrying of it (``motion.tip``), or, with the
    ``swing`` law, the luffing boom under it (``systems.LandingLuff``) on the rope's angle
    delayed by Drake's ``DiscreteTimeDelay`` (``make_cable_delay``), or with a scaled delay by
    ``systems.ScheduledDelayLine`` on the paid-out length, the plant's ``plant_state`` and its
    load cell (``plant_loads``' tension), with the tip's height over the deck from that tip."""
    if swing is None:
        return LandingTip(motion.tip, motion.relative)
    numbers = landing_swing_numbers(swing, scene, container)
    luff = builder.AddSystem(LandingLuff(numbers, swing.feedback.sample_period))
    builder.Connect(motion.ship, luff.ship_input)
    builder.Connect(plant_state, luff.cargo_input)
    tension = builder.AddSystem(MatrixGain(_rows(2, [0])))  # the load cell: the rope's tension
    builder.Connect(plant_loads, tension.get_input_port())
    builder.Connect(tension.get_output_port(), luff.tension_input)
    if swing.scale_delay:
        f = swing.feedback
        delay = builder.AddSystem(ScheduledDelayLine(
            f.sample_period, f.delay_steps, numbers.delay_length,
            delay_capacity(swing, scene, container), 3,
        ))  # fmt: skip
        builder.Connect(luff.cable_output, delay.signal_input)
        hoist = _affine(builder, np.vstack([_rows(6, [4, 5]), np.zeros((1, 6))]), np.zeros(3))
        builder.Connect(plant_state, hoist.get_input_port())
        builder.Connect(hoist.get_output_port(), delay.hoist_input)
        builder.Connect(delay.delayed_output, luff.delayed_cable_input)
    else:
        delay = builder.AddSystem(make_cable_delay(swing.feedback))
        builder.Connect(luff.cable_output, delay.get_input_port())
        builder.Connect(delay.get_output_port(), luff.delayed_cable_input)
    both = builder.AddSystem(Multiplexer([4, 3]))
    builder.Connect(luff.tip_output, both.get_input_port(0))
    builder.Connect(motion.deck, both.get_input_port(1))
    relative = _affine(builder, _rows(7, [1, 3]) - _rows(7, [4, 5]), [0.0, 0.0])
    builder.Connect(both.get_output_port(), relative.get_input_port())
    return LandingTip(luff.tip_output, relative.get_output_port(), luff, luff.boom_output, delay)


def landing_wind(wind: Wind | None, scene: LandingScene) -> WindComponents | None:
    """The realisation of ``wind`` at the cargo in the crane's frame (``seas.wind``), or
    None."""
    return None if wind is None else wind_components(wind, scene.slew)


def landing_drag(wind: Wind | None, drag: CargoDrag | None, container: Container):
    """The air's drag on the cargo: ``drag``, or the container's (``params.wind.container_drag``)
    in a wind; None in still air."""
    if wind is None:
        return None
    return container_drag(container) if drag is None else drag


def mean_wind(wind: WindComponents | None) -> tuple:
    """(w_x, w_z) [m/s]: the realisation's mean (its first component, at omega 0), or still
    air."""
    return (0.0, 0.0) if wind is None else (float(wind.c[0, 0].real), float(wind.c[1, 0].real))


def AddLandingWind(builder, wind: WindComponents, plant) -> None:
    """The air's velocity at the cargo [w_x, w_z] as Drake primitives (``AddComponentSum`` and
    a ``MatrixGain`` that picks the two rows' values) into the plant's ``wind`` input."""
    sums = AddComponentSum(builder, wind.c, wind.omega, "landing_wind")
    pick = builder.AddSystem(MatrixGain(_rows(6, [0, 3])))
    builder.Connect(sums, pick.get_input_port())
    builder.Connect(pick.get_output_port(), plant.wind_input)


def AddLandingRoutine(
    builder, routine: LandingRoutine, hoist: Hoist, weight: float, motion, gap_port,
    relative_port, paid_out_port,
) -> LandingRoutineController:  # fmt: skip
    """The landing routine (``LandingRoutineController``) on the measured gap [g, g'], the
    tip's height over the deck [r, r'] and the winch [L, L'], its record of r before the
    start from ``motion`` = (c, omega, scene, offset) (``relative_before``); returns it (its
    ``command_output`` is left to the caller)."""
    c, omega, scene, *offset = motion
    before = relative_before(c, omega, scene, routine, hoist, weight, *offset)
    ctrl = builder.AddSystem(LandingRoutineController(routine, hoist, weight, before))
    builder.Connect(gap_port, ctrl.gap_input)
    builder.Connect(relative_port, ctrl.relative_input)
    builder.Connect(paid_out_port, ctrl.paid_out_input)
    return ctrl


def build_landing(
    sea: SeaState,
    crane: RaoTable,
    lighter: RaoTable,
    scene: LandingScene = LandingScene(),
    container: Container = Container(),
    hoist: Hoist = Hoist(),
    routine: LandingRoutine = LandingRoutine(),
    swing: LandingSwing | None = None,
    wind: Wind | None = None,
    drag: CargoDrag | None = None,
) -> LandingDiagram:
    """The landing's diagram (module docstring), with the in-plane ``swing`` law on the luff
    (``params.landing.LandingSwing``) or the boom held (None), in a ``wind``
    (``params.wind.Wind``, on the cargo's ``drag``: ``landing_drag``) or still air."""
    g = THESIS_GRAVITY
    p = landing_numbers(container, hoist, g, landing_drag(wind, drag, container))
    builder = DiagramBuilder()
    c, omega = point_motions(sea, crane, lighter, scene)
    motion = AddLandingMotion(builder, c, omega, scene)
    plant = builder.AddSystem(LandingPlant(p))
    air = landing_wind(wind, scene)
    if air is not None:
        AddLandingWind(builder, air, plant)
    tip = AddLandingTip(builder, motion, plant.state_output, plant.loads_output, swing, scene,
                        container)  # fmt: skip
    builder.Connect(tip.tip, plant.tip_input)
    builder.Connect(motion.deck, plant.deck_input)
    # the routine's measurements: the gap (the cargo's bottom above the deck) and the winch
    both = builder.AddSystem(Multiplexer([6, 3]))
    builder.Connect(plant.state_output, both.get_input_port(0))
    builder.Connect(motion.deck, both.get_input_port(1))
    # physics.landing.bottom_gap as a matrix: y - y_D - h/2, and its rate y' - y_D'
    gap = _affine(builder, _rows(9, [1, 3]) - _rows(9, [6, 7]), [-0.5 * container.height, 0.0])
    builder.Connect(both.get_output_port(), gap.get_input_port())
    winch = builder.AddSystem(MatrixGain(_rows(6, [4, 5])))
    builder.Connect(plant.state_output, winch.get_input_port())
    numbers = landing_swing_numbers(swing, scene, container)
    start = landing_start(c, omega, scene, container, p, numbers, mean_wind(air))
    ctrl = AddLandingRoutine(
        builder, routine, hoist, p.mass * g, (c, omega, scene, start.tip_offset),
        gap.get_output_port(),
        tip.relative, winch.get_output_port(),
    )  # fmt: skip
    builder.Connect(ctrl.command_output, plant.winch_input)
    logs = {
        "state": LogVectorOutput(plant.state_output, builder, LOG_PERIOD),
        "loads": LogVectorOutput(plant.loads_output, builder, LOG_PERIOD),
        "gap": LogVectorOutput(gap.get_output_port(), builder, LOG_PERIOD),
        "phase": LogVectorOutput(ctrl.phase_output, builder, LOG_PERIOD),
        "command": LogVectorOutput(ctrl.command_output, builder, LOG_PERIOD),
        "tip": LogVectorOutput(tip.tip, builder, LOG_PERIOD),
        "deck": LogVectorOutput(motion.deck, builder, LOG_PERIOD),
    }
    if tip.boom is not None:
        logs["boom"] = LogVectorOutput(tip.boom, builder, LOG_PERIOD)
    return LandingDiagram(builder.Build(), plant, tip.luff, tip.delay, logs, start)


@dataclass
class LandingDiagram:
    """``build_landing``'s diagram, its ``plant``, ``luff`` and its ``delay`` (None: the boom
    held), its loggers, and the ``start`` (``LandingStart``)."""

    diagram: object
    plant: object
    luff: object
    delay: object
    logs: dict
    start: LandingStart

    def initial_context(self, simulator) -> None:
        """Put the start in ``simulator``'s context: the plant's state and, with the swing law,
        the luff and the delay line full of the rope's angle."""
        ctx = simulator.get_mutable_context()
        self.plant.set_state(self.plant.GetMyMutableContextFromRoot(ctx), self.start.state)
        if self.luff is not None:
            self.luff.set_luff(self.luff.GetMyMutableContextFromRoot(ctx), self.start.luff)
            fill_delay_line(ctx, self.delay, self.start.rope_angle)


def landing_metrics(rec: LandingRecord, container: Container, hoist: Hoist) -> dict:
    """The landing's criteria (module docstring), from its record: the touchdown's, the
    lift-off's, the rope's and EN 13852-1's."""
    g = THESIS_GRAVITY
    weight = container.mass * g
    push, tension = rec.loads[1], rec.loads[0]
    contact = push > 0.0
    lift = np.flatnonzero(rec.phase >= PHASES.index("lift"))
    lift_start = int(lift[0]) if lift.size else rec.t.size
    # the first sample on the deck, and the first off it after the lift began (or none)
    first = int(np.argmax(contact)) if np.any(contact) else rec.t.size
    off = np.flatnonzero(~contact[lift_start:])
    leave = lift_start + int(off[0]) if off.size else rec.t.size
    out = {"touchdown_time_s": math.nan, "impact_speed_m_s": math.nan, "touchdown_phase": None}
    if first < rec.t.size:
        out["touchdown_time_s"] = float(rec.t[first])
        # the phase it touched in: descend (or, naive, from the start); lower or hover is the
        # deck rising into the cargo before the routine chose to land
        out["touchdown_phase"] = PHASES[int(rec.phase[first])]
        out["impact_speed_m_s"] = float(-rec.gap[1, max(first - 1, 0)])  # just before
        landed = contact[first : max(lift_start, first + 1)]
        out["recontacts"] = int(np.count_nonzero(landed[1:] & ~landed[:-1]))
    else:
        out["recontacts"] = 0
    untouched = ~np.cumsum(contact).astype(bool)
    out["slack_before_touchdown_s"] = float(np.sum((tension == 0.0) & untouched) * LOG_PERIOD)
    out["snap_load_factor"] = float(np.max(tension) / weight)
    out.update(swing_metrics(rec, first, leave))
    out["landing_snap_load_factor"] = float(np.max(tension[: max(lift_start, 1)]) / weight)
    out.update(lift_off_metrics(rec, contact, lift_start, leave, weight))
    # EN 13852-1's hoisting speed, V_H = K_H sqrt(V_D^2 + V_C^2), from the deck's and the
    # tip's significant vertical velocities (2 sigma over the run; K_H = 1 here: multiply by
    # the edition's factor), against the winch's speed
    if rec.deck is not None and rec.tip is not None:
        v_d = float(significant(rec.deck[1]))
        v_c = float(significant(rec.tip[3]))
        need = float(required_hoist_speed(v_d, v_c, 1.0))
        out["deck_velocity_significant_m_s"] = v_d
        out["tip_velocity_significant_m_s"] = v_c
        out["required_hoist_speed_kh1_m_s"] = need
        out["winch_speed_over_required_kh1"] = hoist.winch_speed / need if need > 0 else math.inf
    out["dynamic_amplification_factor"] = dynamic_amplification(container.mass / 1000.0)
    out["landed"] = bool(np.any(rec.phase >= PHASES.index("landed")))
    return out


def swing_metrics(rec: LandingRecord, first: int, leave: int) -> dict:
    """The cargo's largest swing [deg] (the rope's angle from the vertical in the crane's
    plane, ``physics.landing.rope_angle``) on its way down, before it first touches the deck
    (sample ``first``), and on its way up, from its lift-off (sample ``leave``); NaN where
    there is no such stretch. With the swing law, also the luff's range [deg] and its largest
    rate over the drive's limit."""
    if rec.tip is None:
        return {}
    theta, _ = rope_angle(*rec.state[:4], *rec.tip)
    angle = np.degrees(np.abs(theta))
    down, up = angle[:first], angle[leave:]
    out = {
        "approach_swing_deg": float(np.max(down)) if down.size else math.nan,
        "lift_swing_deg": float(np.max(up)) if up.size else math.nan,
    }
    if rec.boom is not None:
        out["luff_range_deg"] = float(np.degrees(np.ptp(rec.boom[0])))
        out["luff_rate_peak_rad_s"] = float(np.max(np.abs(rec.boom[1])))
    return out


def lift_off_metrics(rec: LandingRecord, contact, lift_start: int, leave: int,
                     weight: float) -> dict:  # fmt: skip
    """The lift-off's criteria: when the routine began to lift (sample ``lift_start``), when
    the cargo left the deck (``leave``: the first sample off it after the lift began),
    whether it hit the deck again after that (a re-hit), the rope's peak tension over the
    weight from the lift's start, and whether (and when) the cargo reached its
    clearance."""
    out = {
        "lift_start_s": math.nan, "liftoff_time_s": math.nan, "rehit": False,
        "rehit_time_s": math.nan, "lift_snap_load_factor": math.nan, "lifted": False,
    }  # fmt: skip
    if lift_start >= rec.t.size:
        return out
    out["lift_start_s"] = float(rec.t[lift_start])
    out["lift_snap_load_factor"] = float(np.max(rec.loads[0, lift_start:]) / weight)
    if leave < rec.t.size:
        out["liftoff_time_s"] = float(rec.t[leave])
        again = np.flatnonzero(contact[leave:])
        if again.size:
            out["rehit"] = True
            out["rehit_time_s"] = float(rec.t[leave + int(again[0])])
    out["lifted"] = bool(np.any(rec.phase == PHASES.index("lifted")))
    if out["lifted"]:
        out["lifted_time_s"] = float(rec.t[int(np.argmax(rec.phase == PHASES.index("lifted")))])
    return out


def simulate_landing(
    sea: SeaState,
    crane: RaoTable,
    lighter: RaoTable,
    horizon: float,
    scene: LandingScene = LandingScene(),
    container: Container = Container(),
    hoist: Hoist = Hoist(),
    routine: LandingRoutine = LandingRoutine(),
    accuracy: float = 1e-6,
    step: float | None = None,
    swing: LandingSwing | None = None,
    wind: Wind | None = None,
    drag: CargoDrag | None = None,
) -> LandingRecord:
    """Build and run one landing for ``horizon`` seconds (module docstring), with the in-plane
    ``swing`` law on the luff or the boom held (None), in a ``wind`` (on the cargo's ``drag``)
    or still air: Drake's RK3 at ``accuracy`` with steps of at most 10 ms, or (``step``) in
    fixed steps of that size, as the landing lanes step (``lanes.landing``)."""
    require(math.isfinite(horizon) and 0 < horizon <= 3600, "horizon", "in (0, 3600] s", horizon)
    built = build_landing(sea, crane, lighter, scene, container, hoist, routine, swing, wind, drag)
    sim = Simulator(built.diagram)
    ctx = sim.get_mutable_context()
    built.initial_context(sim)
    integrator = sim.get_mutable_integrator()
    if step is None:
        integrator.set_target_accuracy(accuracy)
        integrator.set_maximum_step_size(0.01)
    else:
        require(math.isfinite(step) and 0 < step <= 0.01, "step", "in (0, 0.01] s", step)
        integrator.set_fixed_step_mode(True)
        integrator.set_maximum_step_size(step)
    sim.AdvanceTo(horizon)
    data = {k: log.FindLog(ctx) for k, log in built.logs.items()}
    rec = LandingRecord(
        t=data["state"].sample_times(),
        state=data["state"].data(),
        loads=data["loads"].data(),
        gap=data["gap"].data(),
        phase=data["phase"].data()[0],
        command=data["command"].data()[0],
        tip=data["tip"].data(),
        deck=data["deck"].data(),
        boom=data["boom"].data() if "boom" in data else None,
    )
    rec.metrics = landing_metrics(rec, container, hoist)
    return rec
