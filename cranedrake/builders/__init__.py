"""The functions that wire diagrams, one module per scenario family, made of the public
``AddXxx(builder, ...)`` helpers of ``parts`` (which a user can reuse to wire their own):

* ``crane``: ``build_crane_diagram``, the planar crane on a ship (Figs 6.3, 6.5, 6.7);
* ``platform``: ``AddPlatform`` and ``build_platform_diagram``, the ship-motion platform
  (Fig 4.9);
* ``experiment``: ``build_scale_experiment``, the scale crane on the platform with its sensors
  (Figs 6.4, 6.6).

Every ``simulate`` returns a ``cranedrake.files.record.RunRecord``.
"""

from cranedrake.builders.crane import BoomDrive, CraneDiagram, build_crane_diagram
from cranedrake.builders.experiment import (
    EXPERIMENT_CONFIG,
    ExperimentDiagram,
    build_scale_experiment,
)
from cranedrake.builders.parts import (
    BOOM_MOTION,
    BOOM_STATE,
    CABLE,
    TIP,
    TORQUE,
    AddBoomCargoPlant,
    AddBoomPid,
    AddBoomReference,
    AddBoomTipKinematics,
    AddCableDelay,
    AddLoggers,
    AddShipMotion,
    fill_delay_line,
    motion_channel,
    run_simulation,
    simulator_config,
    start_boom_on_reference,
)
from cranedrake.builders.platform import (
    AddEulerRateIntegrator,
    AddPlatform,
    Platform,
    PlatformDiagram,
    build_platform_diagram,
    simulate_euler_angles,
)
from cranedrake.builders.strike import PlanarStrikeGeometry, StrikeMonitor, min_boom_clearance

__all__ = [
    "AddBoomCargoPlant",
    "AddBoomPid",
    "AddBoomReference",
    "AddBoomTipKinematics",
    "AddCableDelay",
    "AddEulerRateIntegrator",
    "AddLoggers",
    "AddPlatform",
    "AddShipMotion",
    "BOOM_MOTION",
    "BOOM_STATE",
    "BoomDrive",
    "build_crane_diagram",
    "build_platform_diagram",
    "build_scale_experiment",
    "CABLE",
    "CraneDiagram",
    "EXPERIMENT_CONFIG",
    "ExperimentDiagram",
    "fill_delay_line",
    "min_boom_clearance",
    "motion_channel",
    "Platform",
    "PlatformDiagram",
    "run_simulation",
    "simulate_euler_angles",
    "simulator_config",
    "start_boom_on_reference",
    "PlanarStrikeGeometry",
    "StrikeMonitor",
    "TIP",
    "TORQUE",
]
