"""The study's lanes: every (controller, heading, Tp, seed, Hs) as one lane of the batch engine,
realised once per (heading, Tp, seed) at Hs = 1 m and scaled (``OperabilityLanes``, a
``cranedrake.lanes.study`` lane source).
"""

from __future__ import annotations

import hashlib
import pickle

import numpy as np

from cranedrake.lanes import crane3d as lanes3d
from cranedrake.lanes import planar as lanes2d
from cranedrake.operability.study import OperabilityStudy
from cranedrake.seas.ship_motion import MotionComponents

__all__ = ["OperabilityLanes", "SelectedLanes"]


class OperabilityLanes:
    """The study's lanes as a ``cranedrake.lanes.study`` lane source; ``feedbacks[c][j][i]`` is the
    ``DelayedFeedback`` (or None) of controller c at heading j and Tp i (``feedback_table``).
    A worker realises each (heading, Tp, seed) once (kept while its chunks need it)."""

    def __init__(self, study: OperabilityStudy, feedbacks):
        self.study, self.feedbacks = study, feedbacks
        self._cache: dict = {}

    def __getstate__(self):
        return {"study": self.study, "feedbacks": self.feedbacks}

    def __setstate__(self, state):
        self.__init__(state["study"], state["feedbacks"])

    def __len__(self) -> int:
        return int(np.prod(self.study.shape))

    @property
    def components(self) -> int:
        return self.study.grid.components

    @property
    def statistics(self) -> tuple:
        return self.study.statistics

    #: The study's fields the runs do not depend on: its name (the folder says it), what the
    #: evaluation judges them by and the tables it weighs them with.
    POST_PROCESSING = ("name", "criteria", "sea_table", "scale_table", "weather_windows")

    def fingerprint(self) -> str:
        """What the runs depend on: the study's fields but ``POST_PROCESSING``, the RAO table
        by its numbers (not the name or the path it was read from), and the laws. The same
        study resumes from any folder and after a change of its criteria alone (the rounds of
        the Hs bracketing whose cells that changes are refused, naming ``--fresh``)."""
        runs = {k: v for k, v in vars(self.study).items() if k not in self.POST_PROCESSING}
        rao = runs.pop("rao")
        runs["rao"] = (rao.omega.tobytes(), rao.heading.tobytes(), rao.rao.tobytes())
        return hashlib.sha256(pickle.dumps((runs, self.feedbacks), protocol=4)).hexdigest()

    def _cached(self, key, make):
        if key not in self._cache:
            if len(self._cache) > 64:
                self._cache.clear()
            self._cache[key] = make()
        return self._cache[key]

    def _unit(self, j: int, i: int, s: int) -> MotionComponents:
        return self._cached((j, i, s), lambda: self.study.unit_motion(j, i, s))

    def _wind(self, j: int, s: int):
        return self._cached(("wind", j, s), lambda: self.study.unit_wind(j, s))

    def lanes(self, start: int, stop: int) -> list:
        st = self.study
        out = []
        for index in range(start, stop):
            c, j, i, s, k = np.unravel_index(index, st.shape)
            unit = self._unit(int(j), int(i), int(s))
            hs = st.grid.hs[k]
            motion = MotionComponents(c=unit.c * hs, omega=unit.omega)
            fb = self.feedbacks[c][j][i]
            still = st.start == "stationary"
            mru = None if fb is None else st.mru  # the laws read the ship through it
            if st.crane3d is None:
                out.append(lanes2d.Lane(st.crane, motion, fb, stationary=still, mru=mru))
            else:
                wind = self._wind(int(j), int(s))
                out.append(
                    lanes3d.Lane3d(st.crane3d, motion, fb, stationary=still, mru=mru, wind=wind)
                )
        return out


# -- the gain design -------------------------------------------------------------------------


class SelectedLanes:
    """Some of a lane source's lanes, by their indices in it (``selection``), as a lane source
    of their own: a round of the Hs bracketing (``run.run_operability``)."""

    def __init__(self, source, selection):
        self.source, self.selection = source, np.asarray(selection, dtype=np.int64)

    def __len__(self) -> int:
        return int(self.selection.size)

    @property
    def components(self) -> int:
        return self.source.components

    @property
    def statistics(self) -> tuple:
        return self.source.statistics

    def fingerprint(self) -> str:
        digest = hashlib.sha256(self.source.fingerprint().encode())
        digest.update(self.selection.tobytes())
        return digest.hexdigest()

    def lanes(self, start: int, stop: int) -> list:
        return [self.source.lanes(int(i), int(i) + 1)[0] for i in self.selection[start:stop]]
