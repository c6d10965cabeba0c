"""Parameters of the cranes, the ship motion, the controllers, the platform and the experiment,
with the thesis presets: one module each, every name re-exported here (``params.tacs1()``,
``params.Sensors``, ...).

All values are SI; ranges are checked in each dataclass's ``__post_init__`` and refused with a
``ParameterError`` that names the parameter, the allowed range and the value given.
"""

from cranedrake.params._checks import ParameterError, excerpt, require
from cranedrake.params.crane import Boom, Cargo, Crane, DelayedFeedback, PidGains
from cranedrake.params.experiment import SCALE_SERVO, BoomServo, Sensors
from cranedrake.params.motion import Harmonic, ShipMotion
from cranedrake.params.mru import Mru
from cranedrake.params.observer import CableObserver
from cranedrake.params.platform import (
    BALDOR,
    PLATFORM_BACKLASH,
    PLATFORM_DRIVE,
    PLATFORM_ENCODER,
    PLATFORM_WRIST,
    CarpalWrist,
    DcMotor,
    LegDrive,
)
from cranedrake.params.presets import (
    BOOM_POLE_OVER_OMEGA0,
    MAX_POLE_OVER_OMEGA0,
    REAL_SEA_CARGO_DAMPING,
    SCALE,
    SCALE_CONTROL,
    SCALE_OBSERVER,
    TACS_BOOM_LENGTH,
    TACS_BOOM_MASS,
    TACS_CABLE_LENGTH,
    TACS_CARGO_MASS,
    TACS_CONTROL,
    TACS_CRANE2_OUTBOARD,
    TACS_CRANE2_POSITION,
    TACS_KG,
    TACS_LUFF_ANGLE,
    TACS_PIVOT_ABOVE_SLEW_RING,
    TACS_SLEW_RING_ABOVE_KEEL,
    design_crane,
    scale_model,
    scale_model_resonant_motion,
    tacs1,
    tacs1_resonant_motion,
)

__all__ = [
    "BALDOR",
    "Boom",
    "BOOM_POLE_OVER_OMEGA0",
    "BoomServo",
    "CableObserver",
    "Cargo",
    "CarpalWrist",
    "Crane",
    "DcMotor",
    "DelayedFeedback",
    "design_crane",
    "excerpt",
    "Harmonic",
    "LegDrive",
    "Mru",
    "MAX_POLE_OVER_OMEGA0",
    "ParameterError",
    "PidGains",
    "PLATFORM_BACKLASH",
    "PLATFORM_DRIVE",
    "PLATFORM_ENCODER",
    "PLATFORM_WRIST",
    "REAL_SEA_CARGO_DAMPING",
    "require",
    "SCALE",
    "SCALE_CONTROL",
    "SCALE_OBSERVER",
    "scale_model",
    "scale_model_resonant_motion",
    "SCALE_SERVO",
    "Sensors",
    "ShipMotion",
    "tacs1",
    "tacs1_resonant_motion",
    "TACS_BOOM_LENGTH",
    "TACS_BOOM_MASS",
    "TACS_CABLE_LENGTH",
    "TACS_CARGO_MASS",
    "TACS_CONTROL",
    "TACS_CRANE2_OUTBOARD",
    "TACS_CRANE2_POSITION",
    "TACS_KG",
    "TACS_LUFF_ANGLE",
    "TACS_PIVOT_ABOVE_SLEW_RING",
    "TACS_SLEW_RING_ABOVE_KEEL",
]
from cranedrake.params.crane3d import (
    ActuatorLimits,
    Crane3d,
    Slew,
    SwingFeedback,
    scale_model_3d,
    slewing,
    tacs1_3d,
)

__all__ += [
    "ActuatorLimits",
    "Crane3d",
    "Slew",
    "SwingFeedback",
    "scale_model_3d",
    "slewing",
    "tacs1_3d",
]
from cranedrake.params import wind  # noqa: E402
from cranedrake.params.wind import CargoDrag, Wind, container_drag  # noqa: E402

__all__ += ["CargoDrag", "Wind", "container_drag", "wind"]
