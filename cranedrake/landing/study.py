"""Many landings and lift-offs over seeds and sea states, and the verdict on each (issue 28):
which transfers are safe, the probability of a safe one per sea state and landing mode, the
limiting Hs of a transfer and the percent of a sea-state table's time a transfer is possible.

**The criteria** (``TransferCriteria``), in the terms of offshore practice:

* a safe landing: the cargo touched the deck at an impact speed within ``impact_limit``, and
  the rope's peak tension up to the lift stayed within the dynamic amplification factor of
  the marine lifting guidelines, DAF = 1 + 0.25 sqrt(100 / SHL) (SHL the cargo's mass in
  tonnes, ``physics.hoist.dynamic_amplification``), or ``snap_limit`` if given;
* a safe lift-off: the cargo left the deck and reached its clearance without hitting the deck
  again (a re-hit), the rope's peak tension from the lift's start within the same limit;
* a safe transfer: both, the cargo clear of the deck within ``window_s`` of the start;
* with a ``swing_limit_deg``, also the cargo's swing on its way down and up within it (the
  swing studies' criterion: 5 deg; with the boom held, the swing no controller damps; with a
  landing scenario's ``controller``, the swing its law on the luff leaves).

``transfer_verdict(metrics, criteria, container)`` says which of these a landing's metrics
(``builders.landing.landing_metrics``) meet. ``run_transfers`` runs the landings of one setup
over sea states and seeds in the landing lanes (``lanes.landing``: each lane the reduced model
under the routine, on the diagram's own functions), and ``summarise`` gives per sea state and
mode the shares, the impact speeds' mean, 95th percentile and largest, the re-hit probability
and the largest snap factor. ``limiting_hs`` is the largest Hs at which at least
``required`` of the transfers are safe (linear between the Hs simulated), and
``percent_transfer`` the percent of a sea-state table's time below it
(``seas.sea_tables.SeaStateTable.percent_operable``, the swing study's own).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from cranedrake.params import require
from cranedrake.params.landing import MODES, Container
from cranedrake.physics.hoist import dynamic_amplification
from cranedrake.seas.sea_tables import period_points

#: ASSUMPTION: the largest safe touchdown speed [m/s], 2 ft/s: the sources at hand give no
#: standard's number for a container on a lighter's deck; set the one your operation uses.
IMPACT_LIMIT = 0.61  # 2 ft/s
#: ASSUMPTION: the time [s] a transfer may take, from the cargo hanging at its start height to
#: its being lifted clear again.
WINDOW_S = 600.0
#: How long [s] a study's landing runs on after its cargo is lifted clear (a re-hit later
#: than that is the next lift's business): the lanes stop there.
AFTER_LIFTED_S = 10.0
#: The issue's goal: a landing sea is one where at least this share of transfers is safe.
REQUIRED = 0.95


@dataclass(frozen=True)
class TransferCriteria:
    """What makes a landing and its lift-off safe (module docstring): the ``impact_limit``
    [m/s], the ``snap_limit`` (peak rope tension over the weight; None: the DAF of the lifting
    guidelines for the cargo's mass), the ``window_s`` [s] and the ``required`` share of
    safe transfers for a landing sea, and the ``swing_limit_deg`` (None: no swing
    criterion)."""

    impact_limit: float = IMPACT_LIMIT
    snap_limit: float | None = None
    window_s: float = WINDOW_S
    required: float = REQUIRED
    swing_limit_deg: float | None = None

    def __post_init__(self):
        require(
            math.isfinite(self.impact_limit) and 0 < self.impact_limit <= 10,
            "impact_limit", "in (0, 10] m/s", self.impact_limit,
        )  # fmt: skip
        if self.snap_limit is not None:
            require(
                math.isfinite(self.snap_limit) and 1 <= self.snap_limit <= 10,
                "snap_limit", "in [1, 10] (peak tension over the weight), or null",
                self.snap_limit,
            )  # fmt: skip
        require(
            math.isfinite(self.window_s) and 10 <= self.window_s <= 3600,
            "window_s", "in [10, 3600] s", self.window_s,
        )  # fmt: skip
        require(
            math.isfinite(self.required) and 0 < self.required <= 1,
            "required", "in (0, 1]", self.required,
        )  # fmt: skip
        if self.swing_limit_deg is not None:
            require(
                math.isfinite(self.swing_limit_deg) and 0 < self.swing_limit_deg <= 45,
                "swing_limit_deg", "in (0, 45] deg, or null", self.swing_limit_deg,
            )  # fmt: skip

    def snap(self, container: Container) -> float:
        """The snap factor allowed for ``container``: ``snap_limit`` or the DAF."""
        if self.snap_limit is not None:
            return self.snap_limit
        return float(dynamic_amplification(container.mass / 1000.0))


def transfer_verdict(metrics: dict, criteria: TransferCriteria, container: Container) -> dict:
    """Which of the criteria (module docstring) a landing's ``metrics`` meet:
    ``landing_safe``, ``liftoff_safe``, ``transfer_safe`` (bools)."""
    snap = criteria.snap(container)
    speed = metrics["impact_speed_m_s"]
    landed = math.isfinite(speed)
    landing = (
        landed and speed <= criteria.impact_limit and (metrics["landing_snap_load_factor"] <= snap)
    )
    lift_snap = metrics["lift_snap_load_factor"]
    liftoff = (
        bool(metrics["lifted"]) and not metrics["rehit"] and math.isfinite(lift_snap)
        and lift_snap <= snap
    )  # fmt: skip
    if criteria.swing_limit_deg is not None:
        limit = criteria.swing_limit_deg
        landing = landing and metrics["approach_swing_deg"] <= limit
        liftoff = liftoff and metrics["lift_swing_deg"] <= limit
    done = metrics.get("lifted_time_s", math.inf) <= criteria.window_s
    return {"landing_safe": landing, "liftoff_safe": liftoff,
            "transfer_safe": landing and liftoff and done}  # fmt: skip


def landing_wind_for(setup, sea, seed: int):
    """The setup's wind (or None) for a landing in ``sea`` with ``seed``: the seed replaces the
    wind's as it replaces the sea's, and a wind along the sea (``wind_along_sea``: its heading
    null in the file) turns with the sea's heading."""
    wind = getattr(setup, "wind", None)
    if wind is None:
        return None
    wind = replace(wind, seed=seed)
    return replace(wind, heading=sea.heading) if setup.wind_along_sea else wind


def run_transfers(setup, seas, seeds: int, modes=MODES, criteria=TransferCriteria(),
                  compiled: bool = True, progress=None) -> list:  # fmt: skip
    """Each landing of ``setup`` (``files.scenario_landing.LandingSetup``) in each of ``seas``
    (``SeaState``s; their seeds replaced by 0 .. ``seeds`` - 1) in each of ``modes``, over
    ``criteria.window_s``, in the landing lanes: a row per landing (sea index, seed, mode, the
    metrics and the verdict)."""
    from cranedrake.lanes.landing import LandingLane, run_landing_lanes

    require(isinstance(seeds, int) and 1 <= seeds <= 10_000, "seeds", "in [1, 10000]", seeds)
    for mode in modes:
        require(mode in MODES, "modes", " | ".join(MODES), mode)
    keys, lanes = [], []
    for i, sea in enumerate(seas):
        for seed in range(seeds):
            for mode in modes:
                keys.append((i, seed, mode))
                lanes.append(LandingLane(
                    replace(sea, seed=seed), setup.crane_table, setup.lighter_table,
                    setup.scene, setup.container, setup.hoist, replace(setup.routine, mode=mode),
                    setup.swing, landing_wind_for(setup, sea, seed), setup.drag,
                ))  # fmt: skip
    metrics = run_landing_lanes(lanes, criteria.window_s, compiled=compiled, progress=progress,
                                stop_after_lifted=AFTER_LIFTED_S)  # fmt: skip
    return [
        {"sea": i, "seed": seed, "mode": mode, **m,
         **transfer_verdict(m, criteria, setup.container)}
        for (i, seed, mode), m in zip(keys, metrics, strict=True)
    ]  # fmt: skip


def summarise(rows: list, sea_count: int, modes=MODES) -> dict:
    """Per sea (index) and mode: the landings, the shares of safe landings, lift-offs and
    transfers, the impact speed's mean, 95th percentile and largest [m/s], the re-hit
    probability, the largest snap factor, the mean time to clear [s]."""
    out = {}
    for i in range(sea_count):
        for mode in modes:
            mine = [r for r in rows if r["sea"] == i and r["mode"] == mode]
            if not mine:
                continue
            v = np.array([r["impact_speed_m_s"] for r in mine], float)
            done = np.array([r.get("lifted_time_s", np.nan) for r in mine], float)
            out[(i, mode)] = {
                "landings": len(mine),
                "landing_safe": float(np.mean([r["landing_safe"] for r in mine])),
                "liftoff_safe": float(np.mean([r["liftoff_safe"] for r in mine])),
                "transfer_safe": float(np.mean([r["transfer_safe"] for r in mine])),
                "impact_mean_m_s": float(np.nanmean(v)) if np.any(np.isfinite(v)) else math.nan,
                "impact_p95_m_s": float(np.nanpercentile(v, 95)) if np.any(np.isfinite(v))
                else math.nan,
                "impact_max_m_s": float(np.nanmax(v)) if np.any(np.isfinite(v)) else math.nan,
                "rehit_probability": float(np.mean([r["rehit"] for r in mine])),
                "snap_load_factor_max": float(max(r["snap_load_factor"] for r in mine)),
                "time_to_clear_mean_s": float(np.nanmean(done)) if np.any(np.isfinite(done))
                else math.nan,
            }  # fmt: skip
    return out


def limiting_hs(hs, share, required: float = REQUIRED) -> float:
    """The largest Hs [m] with at least ``required`` of the transfers safe: the share safe at
    each of the increasing ``hs``, linear between them, the first crossing below
    ``required``; 0 if the smallest fails, the largest if none does."""
    hs = np.asarray(hs, dtype=float)
    share = np.asarray(share, dtype=float)
    require(hs.ndim == 1 and hs.size >= 1 and np.all(np.diff(hs) > 0), "hs",
            "increasing Hs [m]", hs)  # fmt: skip
    if share[0] < required:
        return 0.0
    for k in range(1, hs.size):
        if share[k] < required:
            f = (share[k - 1] - required) / (share[k - 1] - share[k])
            return float(hs[k - 1] + f * (hs[k] - hs[k - 1]))
    return float(hs[-1])


def percent_transfer(table, limit: float) -> float:
    """The percent of ``table``'s time (``SeaStateTable``) with Hs below ``limit`` [m]: the
    transfer's operability."""
    return table.percent_operable(np.full(len(table.labels), float(limit)))


def table_seas(table, hs_points, base, period_spread: bool = False):
    """A ``SeaState`` at each of ``hs_points`` [m]: ``base``'s spectrum, heading and spreading,
    at the most probable Tp of the ``table``'s row whose band holds that Hs (the top row's
    above the table); with ``period_spread``, at each Hs the three periods that stand for the
    row's Tp spread instead (``seas.sea_tables.period_points``), in their order. The seas'
    weights: ``period_weights``."""
    out = []
    for hs in hs_points:
        require(math.isfinite(hs) and hs > 0, "hs_points", "> 0 m", hs)
        rows = np.flatnonzero((table.hs_min <= hs) & (hs <= table.hs_max))
        row = int(rows[-1]) if rows.size else int(np.argmax(table.hs_max))
        periods = [tp for tp, _ in period_points(table, row)] if period_spread else [table.tp[row]]
        out += [replace(base, hs=float(hs), tp=float(tp)) for tp in periods]
    return out


def period_weights(table, period_spread: bool) -> tuple:
    """The weights of the seas ``table_seas`` gives at one Hs: (1,), or the spread's three."""
    if not period_spread or table.tp_range is None:
        return (1.0,)
    return tuple(w for _, w in period_points(table, 0))


@dataclass(frozen=True)
class TransferStudy:
    """A transfer study beside an operability study (``cranedrake operability``'s
    ``transfer`` section): the landing ``setup`` (``files.scenario_landing.LandingSetup``),
    the ``hs`` simulated [m] (each at the sea-state table's Tp), the ``seeds`` per point,
    the landing ``modes`` and the ``criteria``."""

    setup: object
    hs: tuple
    seeds: int = 8
    modes: tuple = MODES
    criteria: TransferCriteria = TransferCriteria()
    period_spread: bool = True  # each Hs at three periods for its Tp spread (table_seas)

    def __post_init__(self):
        hs = tuple(float(h) for h in self.hs)
        require(
            len(hs) >= 1 and all(math.isfinite(h) and 0 < h <= 20 for h in hs)
            and all(b > a for a, b in zip(hs, hs[1:])),
            "hs_m", "increasing Hs in (0, 20] m", self.hs,
        )  # fmt: skip
        object.__setattr__(self, "hs", hs)
        require(isinstance(self.seeds, int) and 1 <= self.seeds <= 10_000, "seeds",
                "an integer in [1, 10000]", self.seeds)  # fmt: skip
        require(len(self.modes) >= 1 and all(m in MODES for m in self.modes), "modes",
                " | ".join(MODES), self.modes)  # fmt: skip


def transfer_limit(rows: list, hs, table, criteria: TransferCriteria, container: Container,
                   mode: str, first: int = 0, weights=(1.0,)) -> dict:  # fmt: skip
    """For one ``mode``, the seas from ``first`` of ``run_transfers``' ``rows``, ``len(weights)``
    at each Hs of ``hs`` (``table_seas``' order), judged by ``criteria``: the share of safe
    transfers at each Hs (over its seas, with their ``weights``), the limiting Hs
    (``limiting_hs``) and the percent of ``table``'s time below it."""
    m = len(weights)

    def safe(sea):
        return np.mean([transfer_verdict(r, criteria, container)["transfer_safe"]
                        for r in rows if r["mode"] == mode and r["sea"] == sea])  # fmt: skip

    share = [float(sum(w * safe(first + k * m + p) for p, w in enumerate(weights)))
             for k in range(len(hs))]  # fmt: skip
    limit = limiting_hs(hs, share, criteria.required)
    return {"transfer_safe": share, "limiting_hs_m": limit,
            "pct_transfer": percent_transfer(table, limit)}  # fmt: skip


def transfer_operability(ts: TransferStudy, table, headings, probability=None,
                         progress=None) -> dict:  # fmt: skip
    """The transfer's operability (module docstring) at each of ``headings`` [rad] (the
    setup's sea turned to each) over ``table``: per heading and mode the share of safe
    transfers at each Hs, the limiting Hs and the percent of the table's time; per mode the
    percent over the headings weighted by ``probability`` (None: uniform)."""
    headings = [float(h) for h in headings]
    p = np.full(len(headings), 1.0 / len(headings)) if probability is None else np.asarray(
        probability, dtype=float)  # fmt: skip
    seas = [s for h in headings for s in table_seas(table, ts.hs, replace(ts.setup.sea, heading=h),
                                                    ts.period_spread)]  # fmt: skip
    rows = run_transfers(ts.setup, seas, ts.seeds, ts.modes, ts.criteria, progress=progress)
    summary = summarise(rows, len(seas), ts.modes)
    weights = period_weights(table, ts.period_spread)
    m = len(weights)
    mid = m // 2  # the statistics by Hs: at the spread's middle period
    n = len(ts.hs) * m
    out = {"hs_m": list(ts.hs), "by_heading": {}, "pct_transfer": {}, "seeds": ts.seeds,
           "period_spread": ts.period_spread, "period_weights": list(weights),
           "criteria": {"impact_limit_m_s": ts.criteria.impact_limit,
                        "snap_limit": ts.criteria.snap(ts.setup.container),
                        "window_s": ts.criteria.window_s, "required": ts.criteria.required,
                        "swing_limit_deg": ts.criteria.swing_limit_deg}}  # fmt: skip
    for mode in ts.modes:
        total = 0.0
        for j, h in enumerate(headings):
            cell = transfer_limit(rows, ts.hs, table, ts.criteria, ts.setup.container, mode,
                                  j * n, weights)  # fmt: skip
            total += p[j] * cell["pct_transfer"]
            at = [j * n + k * m + mid for k in range(len(ts.hs))]
            out["by_heading"].setdefault(f"{math.degrees(h):g}", {})[mode] = {
                **cell,
                "impact_p95_m_s": [summary[(i, mode)]["impact_p95_m_s"] for i in at],
                "rehit_probability": [summary[(i, mode)]["rehit_probability"] for i in at],
                "tp_s": [seas[i].tp for i in at],
            }  # fmt: skip
        out["pct_transfer"][mode] = float(total)
    return out
