"""Real seas: wave spectra and spreading (``spectra``), seeded realisations and the encounter
frequency (``waves``), ship RAOs (``rao``: the built-in ``s175`` and ``tacs1_proxy``, user CSV
tables, the rigid-body transfer to a point), and the ship's motion at the crane as a sum of
sinusoids and as a Drake source of C++ primitives (``ship_motion``)."""

from cranedrake.seas import linear, measured
from cranedrake.seas.measured import AddMeasuredMotion, MeasuredMotion, load_motion_csv
from cranedrake.seas.rao import DOFS, RaoTable, at_point, builtin, s175, tacs1_proxy
from cranedrake.seas.rao_csv import from_csv
from cranedrake.seas.ship_motion import (
    AddShipMotionComponents,
    MotionComponents,
    ShipMotionPorts,
    from_harmonics,
    motion_at_point,
    planar_crane_motion,
)
from cranedrake.seas.spectra import jonswap, pierson_moskowitz, spreading
from cranedrake.seas.waves import SeaState, WaveComponents, encounter_frequency, realise

__all__ = [
    "AddMeasuredMotion",
    "AddShipMotionComponents",
    "at_point",
    "builtin",
    "DOFS",
    "encounter_frequency",
    "from_csv",
    "from_harmonics",
    "jonswap",
    "linear",
    "load_motion_csv",
    "measured",
    "MeasuredMotion",
    "motion_at_point",
    "MotionComponents",
    "pierson_moskowitz",
    "planar_crane_motion",
    "RaoTable",
    "realise",
    "s175",
    "SeaState",
    "ShipMotionPorts",
    "spreading",
    "tacs1_proxy",
    "WaveComponents",
]
