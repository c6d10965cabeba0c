"""The thesis's presets: the T-ACS 1 crane 2 (Table 6.1), the 1/24.175 scale model, their
resonant sea motions (section 6.3) and their controller gains (Figs 6.5-6.7).

Each preset converts the thesis value once, with the thesis value and unit visible beside the
conversion (``ft(121.0)``: the boom is 121 ft long, Table 6.1). Values the thesis leaves open
are parameters with documented default assumptions, marked ``ASSUMPTION``.
"""

from __future__ import annotations

import math

from cranedrake.params._checks import finite as _finite
from cranedrake.params._checks import require
from cranedrake.params.crane import Boom, Cargo, Crane, DelayedFeedback, PidGains
from cranedrake.params.motion import Harmonic, ShipMotion
from cranedrake.params.observer import CableObserver
from cranedrake.units import deg, ft, inch, lb

#: Scale of the model crane, section 6.2 ("1/24.175 scale model of a T-ACS 1 crane").
SCALE = 24.175

# T-ACS 1, Table 6.1, crane 2. The CG is taken on the centreline, KG above the keel.
TACS_KG = ft(21.81)  # KG 21.81 ft
TACS_CRANE2_OUTBOARD = ft(27.17)  # crane 2: 27.17 ft starboard of the centreline
TACS_SLEW_RING_ABOVE_KEEL = ft(69.83)  # bottom of crane 2's slew ring: 69.83 ft above keel
TACS_BOOM_LENGTH = ft(121.0)  # boom length 121 ft
TACS_CABLE_LENGTH = ft(89.0)  # load CG 89 ft below the boom tip (section 6.1): 0.096 Hz
TACS_CARGO_MASS = lb(44_800.0)  # full-size cargo 44,800 lb (section 6.2)

#: ASSUMPTION: boom pivot (heel pin) height above the bottom of the slew ring. Not in the
#: thesis; pedestal cranes of this class carry the heel pin roughly 12 ft above the ring.
TACS_PIVOT_ABOVE_SLEW_RING = ft(12.0)
#: ASSUMPTION: nominal luff angle. 30 deg puts the tip 120 ft above the CG and 132 ft
#: outboard, and the load (89 ft below the tip) about 20 ft above the waterline, over a
#: lighter alongside: consistent with the scale drawing of Fig 6.1.
TACS_LUFF_ANGLE = deg(30.0)
#: ASSUMPTION: boom mass, a 121 ft lattice boom of a 30 LT crane, about 12 t.
TACS_BOOM_MASS = 12_000.0
#: ASSUMPTION: closed-loop pole of the boom PID, as a multiple of the pendulum's w0.
BOOM_POLE_OVER_OMEGA0 = 5.0


#: ASSUMPTION: a luffing drive at most 100 times faster than the pendulum. Faster poles are
#: beyond a crane's hydraulics, and make the loop so stiff that an explicit integrator crawls.
MAX_POLE_OVER_OMEGA0 = 100.0


def design_crane(
    boom: Boom, cargo: Cargo, pole_over_omega0: float = BOOM_POLE_OVER_OMEGA0
) -> Crane:
    """A crane whose boom PID puts its three poles at -pole_over_omega0 w0
    (``PidGains.triple_pole``)."""
    require(
        _finite(pole_over_omega0) and 0 < pole_over_omega0 <= MAX_POLE_OVER_OMEGA0,
        "pole_over_omega0",
        f"in (0, {MAX_POLE_OVER_OMEGA0:g}] (the boom PID's pole over w0)",
        pole_over_omega0,
        "pole",
    )
    probe = Crane(boom, cargo, PidGains(0.0, 0.0, 0.0))
    gains = PidGains.triple_pole(
        probe.effective_boom_inertia, pole_over_omega0 * cargo.natural_frequency
    )
    return Crane(boom, cargo, gains)


def tacs1(
    pole_over_omega0: float = BOOM_POLE_OVER_OMEGA0,
    pivot_above_slew_ring: float = TACS_PIVOT_ABOVE_SLEW_RING,
    luff_angle: float = TACS_LUFF_ANGLE,
    boom_mass: float = TACS_BOOM_MASS,
) -> Crane:
    """The T-ACS 1 crane 2 of Table 6.1 with an 89 ft hoist (section 6.1): no damping.

    The keyword arguments are the values the thesis leaves open (module constants marked
    ASSUMPTION); ``analysis/sensitivity_assumptions.py`` varies them.
    """
    pivot_height = TACS_SLEW_RING_ABOVE_KEEL - TACS_KG + pivot_above_slew_ring
    boom = Boom.from_offsets(
        TACS_CRANE2_OUTBOARD,
        pivot_height,
        length=TACS_BOOM_LENGTH,
        luff_angle=luff_angle,
        mass=boom_mass,
    )
    cargo = Cargo(cable_length=TACS_CABLE_LENGTH, damping=0.0, mass=TACS_CARGO_MASS)
    return design_crane(boom, cargo, pole_over_omega0)


def scale_model(
    pole_over_omega0: float = BOOM_POLE_OVER_OMEGA0, luff_angle: float = TACS_LUFF_ANGLE
) -> Crane:
    """The 1/24.175 scale crane of section 6.2: 3.33 ft cable (0.495 Hz), mu = 0.01 1/s, 3.0 lb.

    Geometry is the T-ACS preset divided by the scale; the boom mass is scaled by SCALE^3
    (ASSUMPTION: the thesis gives neither the model's boom mass nor its inertia).
    """
    full = tacs1(pole_over_omega0, luff_angle=luff_angle)
    b = full.boom
    boom = Boom(
        pivot_distance=b.pivot_distance / SCALE,
        pivot_angle=b.pivot_angle,
        length=b.length / SCALE,
        luff_angle=b.luff_angle,
        mass=b.mass / SCALE**3,
    )
    cargo = Cargo(cable_length=ft(3.33), damping=0.01, mass=lb(3.0))  # 3.33 ft, 0.01 1/s, 3.0 lb
    return design_crane(boom, cargo, pole_over_omega0)


def _check_detuning(detuning) -> None:
    require(
        _finite(detuning) and -0.9 < detuning < 10,
        "detuning",
        "in (-0.9, 10), e.g. 0.15 for +15 %",
        detuning,
    )


def tacs1_resonant_motion(crane: Crane, detuning: float = 0.0) -> ShipMotion:
    """Roll 1 deg at the pendulum's natural frequency, heave 1 ft at twice it (section 6.3).

    ``detuning`` scales both frequencies by (1 + detuning); the thesis detunes by 15 %.
    """
    _check_detuning(detuning)
    f0 = crane.cargo.natural_frequency_hz * (1.0 + detuning)
    return ShipMotion(roll=Harmonic(deg(1.0), f0), heave=Harmonic(ft(1.0), 2 * f0))


def scale_model_resonant_motion(detuning: float = 0.0) -> ShipMotion:
    """Roll 1 deg at 0.5 Hz and heave 0.5 in at 1.0 Hz (sections 6.3, 6.4), optionally detuned."""
    _check_detuning(detuning)
    s = 1.0 + detuning
    return ShipMotion(roll=Harmonic(deg(1.0), 0.5 * s), heave=Harmonic(inch(0.5), 1.0 * s))


#: The pedestal of crane 2 in the ship's axes from the centre of gravity (x forward, y
#: starboard, z down) [m]: 59.5 ft forward of midships, 27.17 ft to starboard, the bottom of the
#: slew ring 69.83 ft above the keel, the CG 21.81 ft above it (Table 6.1). ASSUMPTION: the CG
#: lies at midships (the thesis gives its height only).
TACS_CRANE2_POSITION = (ft(59.5), TACS_CRANE2_OUTBOARD, -(TACS_SLEW_RING_ABOVE_KEEL - TACS_KG))
#: ASSUMPTION: the cargo's linear drag in a real sea, mu [1/s]. The thesis's T-ACS model has
#: none; air drag on a 20 ft container swinging at ~1.5 m/s gives about 5e-4 1/s. With none,
#: the linear response to a continuous spectrum is unbounded at the pendulum's frequency, so
#: the studies of real seas name the value they use and show how much it matters.
REAL_SEA_CARGO_DAMPING = 1e-3

#: Fig 6.5: k = 0.05, tau = 2.5 s on the T-ACS.
TACS_CONTROL = DelayedFeedback(gain=0.05, delay=2.5, sample_period=0.01)
#: Figs 6.6, 6.7: k = 0.5, tau = 0.55 s on the scale model.
SCALE_CONTROL = DelayedFeedback(gain=0.5, delay=0.55, sample_period=0.005)
#: The cable-angle observer for the scale experiment (``systems.CableAngleObserver``): its
#: wave filter at the platform's commanded roll (1 deg at 0.5 Hz: RMS 1 deg / sqrt 2, the
#: frequency 2 pi 0.5 rad/s); damping and model errors at ``CableObserver``'s defaults, not
#: tuned to the calibrated model (docs/controllers.md gives the spread of a tuning sweep).
SCALE_OBSERVER = CableObserver(
    roll_frequency=2.0 * math.pi * scale_model_resonant_motion().roll.frequency_hz,
    roll_rms=scale_model_resonant_motion().roll.amplitude / math.sqrt(2.0),
)
