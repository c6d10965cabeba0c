"""What a study needs of a lane kind (``planar``, ``crane3d``, ``experiment``...): the lane's
type, the names of the statistics its runner returns, and the runner itself. Each lane class
carries its kind (``Lane.KIND``), so that the study runner (``lanes.study``) asks the lane
instead of testing its type, and a new lane kind needs no change there."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass


@dataclass(frozen=True)
class LaneKind:
    """A lane kind: ``run(lanes, horizon, sample_period, components=, compiled=,
    statistics_from=)`` returns a result whose ``statistics()`` is the (lanes,
    len(statistics)) array, columns named by ``statistics``."""

    name: str
    lane_type: type
    statistics: tuple
    run: Callable
    #: The runner's result rebuilt from its statistics array (a resumed study's chunks).
    result_from_statistics: Callable

    def __post_init__(self):
        _BY_STATISTICS[tuple(self.statistics)] = self


_BY_STATISTICS: dict = {}


def kind_by_statistics(names) -> LaneKind:
    """The lane kind whose runner returns the statistics ``names``."""
    try:
        return _BY_STATISTICS[tuple(names)]
    except KeyError:
        raise ValueError(f"no lane kind returns the statistics {list(names)}") from None


def kind_of(lane) -> LaneKind:
    """The kind of ``lane`` (its class's ``KIND``); a clear error for anything else."""
    kind = getattr(type(lane), "KIND", None)
    if not isinstance(kind, LaneKind):
        raise TypeError(
            f"lanes: expected lanes of a lane kind (lanes.planar.Lane, "
            f"lanes.crane3d.Lane3d); got {type(lane).__name__}"
        )
    return kind
