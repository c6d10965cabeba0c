"""Deprecated: the builders moved to ``cranedrake.builders`` (``crane``, ``platform``,
``experiment`` and the shared ``parts``). This module re-exports them for old scripts."""

import warnings

from .builders import (  # noqa: F401
                       BoomDrive,
                       CraneDiagram,
                       ExperimentDiagram,
                       PlatformDiagram,
                       build_crane_diagram,
                       build_platform_diagram,
                       build_scale_experiment,
)

warnings.warn("cranedrake.diagrams is deprecated; import from cranedrake.builders",
              DeprecationWarning, stacklevel=2)
