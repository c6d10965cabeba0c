"""Sea-state tables for operability: how often each sea occurs, and the percent of the time a
crane with a given limiting Hs(Tp) can work.

Two kinds of table, one class (``SeaStateTable``):

* **bins** (sea-state codes): each row a band of Hs [hs_min, hs_max] with one peak period and
  its occurrence in percent. A band is counted workable for the part of it below the limiting
  Hs at its period, taking Hs as evenly spread within the band (ASSUMPTION: the tables give no
  finer split). The default is ``north_atlantic`` (Bales 1983, package data). The file format
  is the package file's: ``sea_state, hs_min_m, hs_max_m, hs_mean_m, occurrence_pct,
  tp_most_probable_s``.
* **scatter** (a user's Hs-Tp scatter diagram): rows ``hs_m, tp_s, probability_pct``; a
  cell counts entirely when its Hs is at or below the limiting Hs at its Tp.

Both must sum to 100 % within ``SUM_TOLERANCE_PCT`` (the published tables are rounded: the
North-Atlantic one sums to 99.8 %, its sea states 0-1 being below the rounding).

``thesis_table_1_1`` is the thesis's Table 1.1 (Pierson-Moskowitz sea states 0-5, Hs in feet
and an "average period"). It gives no occurrences, so it serves as the sea-state scale of the
report (which state each controller reaches), not for percent operability. Its periods are
read as the mean zero-crossing period T_z, the usual "average period" of PM tables, and
converted to T_p by the PM spectrum's own moments: T_z = 2 pi sqrt(m0 / m2), so T_p / T_z =
``pm_tp_over_tz()`` = 1.408. Those periods are those of a fully developed sea in the wind that
raises it: for sea state 3 they give T_p of 4.9-6.3 s, against the North-Atlantic table's 7.5 s
(an ocean's sea states carry swell and are longer).
"""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np
from scipy.special import ndtr, ndtri

from cranedrake.extremes import zero_crossing_period
from cranedrake.files.user_text import read_user_text
from cranedrake.files.yaml_strict import MAX_FILE_BYTES
from cranedrake.params import require
from cranedrake.seas import spectra
from cranedrake.units import ft

#: How far from 100 % a table's occurrences may sum (published tables are rounded) [%].
SUM_TOLERANCE_PCT = 0.5


@dataclass(frozen=True)
class SeaStateTable:
    """A sea-state table (module docstring): per row the Hs band [m] (``hs_min == hs_max`` for
    a scatter cell), the peak period [s] and the occurrence [%] (None: not given)."""

    name: str
    kind: str  # "bins" | "scatter"
    labels: tuple
    hs_min: np.ndarray
    hs_max: np.ndarray
    tp: np.ndarray
    occurrence_pct: np.ndarray | None
    source: str = ""
    tp_range: np.ndarray | None = None  # bins: (rows, 2) the 5th and 95th percentile Tp [s]

    def __post_init__(self):
        require(self.kind in ("bins", "scatter"), "kind", "bins | scatter", self.kind)
        n = len(self.labels)
        require(n >= 1, f"{self.name}: rows", "at least one sea state", n)
        for key in ("hs_min", "hs_max", "tp"):
            a = np.asarray(getattr(self, key), dtype=float)
            object.__setattr__(self, key, a)
            require(
                a.shape == (n,) and np.all(np.isfinite(a)),
                f"{self.name}: {key}",
                f"{n} finite numbers",
                a,
            )
        require(
            np.all(self.hs_min >= 0) and np.all(self.hs_max >= self.hs_min),
            f"{self.name}: Hs bands",
            "0 <= hs_min <= hs_max [m]",
            self.hs_min,
        )
        require(np.all(self.tp > 0), f"{self.name}: periods", "> 0 [s]", self.tp)
        if self.tp_range is not None:
            r = np.asarray(self.tp_range, dtype=float)
            object.__setattr__(self, "tp_range", r)
            require(
                r.shape == (n, 2)
                and np.all(r[:, 0] > 0)
                and np.all(r[:, 0] < self.tp)
                and np.all(self.tp < r[:, 1]),
                f"{self.name}: tp_min_s, tp_max_s",
                "per row 0 < tp_min < the most probable Tp < tp_max [s]",
                r,
            )
        if self.occurrence_pct is not None:
            p = np.asarray(self.occurrence_pct, dtype=float)
            object.__setattr__(self, "occurrence_pct", p)
            require(
                p.shape == (n,) and np.all(np.isfinite(p)) and np.all(p >= 0),
                f"{self.name}: occurrences",
                f"{n} numbers >= 0 [%]",
                p,
            )
            total = float(p.sum())
            require(
                abs(total - 100.0) <= SUM_TOLERANCE_PCT,
                f"{self.name}: occurrences",
                f"summing to 100 % (within {SUM_TOLERANCE_PCT} % for rounding)",
                f"a sum of {total:.3f} %",
            )

    def workable_fraction(self, limiting_hs) -> np.ndarray:
        """Per row, the fraction [0, 1] of its occurrence a crane works in, given its limiting
        Hs at each row's period (an array of the rows' length; module docstring)."""
        lim = np.asarray(limiting_hs, dtype=float)
        if self.kind == "scatter":
            return (self.hs_max <= lim + 1e-12).astype(float)
        width = self.hs_max - self.hs_min
        frac = np.where(
            width > 0,
            (lim - self.hs_min) / np.where(width > 0, width, 1.0),
            (self.hs_max <= lim).astype(float),
        )
        return np.clip(frac, 0.0, 1.0)  # a fraction of a band: 0 below it, 1 above it

    def percent_operable(self, limiting_hs) -> float:
        """The percent of the time workable (``workable_fraction`` weighted by occurrence)."""
        require(
            self.occurrence_pct is not None,
            f"{self.name}: occurrences",
            "given, for percent operability (this table has none)",
            None,
        )
        return float(np.sum(self.workable_fraction(limiting_hs) * self.occurrence_pct))


def _rows(text: str, source: str, columns: tuple, text_columns=("sea_state",)) -> list[dict]:
    """The rows of a CSV table (lines starting with '#' are comments) as dicts of ``columns``,
    each a number except ``text_columns``; a missing column or a value that is not a number
    is named with its row."""
    lines = [line for line in text.splitlines() if line.strip() and not line.startswith("#")]
    reader = csv.DictReader(io.StringIO("\n".join(lines)))
    header = tuple(h.strip() for h in (reader.fieldnames or ()))
    missing = [c for c in columns if c not in header]
    if missing:
        raise ValueError(
            f"{source}: missing column(s) {', '.join(missing)}; a sea-state "
            f"table has the columns {', '.join(columns)}"
        )
    rows = []
    for i, row in enumerate(reader, start=2):
        out = {}
        for c in columns:
            value = (row.get(c) or "").strip()
            try:
                out[c] = value if c in text_columns else float(value)
            except ValueError:
                raise ValueError(
                    f"{source}: row {i}, column {c}: expected a number; got {value!r}"
                ) from None
        rows.append(out)
    if not rows:
        raise ValueError(f"{source}: no rows")
    return rows


BIN_COLUMNS = (
    "sea_state",
    "hs_min_m",
    "hs_max_m",
    "hs_mean_m",
    "occurrence_pct",
    "tp_most_probable_s",
)
SCATTER_COLUMNS = ("hs_m", "tp_s", "probability_pct")


def _read(path) -> str:
    return read_user_text(path, MAX_FILE_BYTES, "sea-state table")


def _columns(text: str) -> set:
    """The column names of a table's header (its first line that is not a comment)."""
    header = next(
        (line for line in text.splitlines() if line.strip() and not line.startswith("#")), ""
    )
    return {h.strip() for h in header.split(",")}


def bins_from_text(text: str, name: str, source: str = "") -> SeaStateTable:
    rows = _rows(text, source or name, BIN_COLUMNS)
    tp_range = None
    if {"tp_min_s", "tp_max_s"} <= _columns(text):
        extra = _rows(text, source or name, ("tp_min_s", "tp_max_s"))
        tp_range = [(r["tp_min_s"], r["tp_max_s"]) for r in extra]
    return SeaStateTable(
        tp_range=tp_range,
        name=name,
        kind="bins",
        labels=tuple(r["sea_state"] for r in rows),
        hs_min=[r["hs_min_m"] for r in rows],
        hs_max=[r["hs_max_m"] for r in rows],
        tp=[r["tp_most_probable_s"] for r in rows],
        occurrence_pct=[r["occurrence_pct"] for r in rows],
        source=source,
    )


def north_atlantic() -> SeaStateTable:
    """The default table: open-ocean North Atlantic, Bales (1983) (package data)."""
    text = resources.files("cranedrake.data").joinpath("sea_states_north_atlantic.csv").read_text()
    return bins_from_text(
        text,
        "north_atlantic",
        "Bales (1983), North Atlantic annual "
        "occurrence (cranedrake/data/sea_states_north_atlantic.csv)",
    )


def from_csv(path, spectrum: str = "jonswap", gamma: float = 3.3) -> SeaStateTable:
    """A user's table: bins (the package file's columns, optionally ``tp_min_s, tp_max_s``) or
    an Hs-Tp scatter diagram (``hs_m, tp_s, probability_pct``), or an Hs-Tz one (``hs_m, tz_s,
    probability_pct``: the mean zero-crossing periods converted to peak periods by the study's
    ``spectrum`` and ``gamma``, ``tp_over_tz``), told apart by the header."""
    text = _read(path)
    names = _columns(text)
    if "hs_m" in names:
        period = "tz_s" if "tz_s" in names and "tp_s" not in names else "tp_s"
        rows = _rows(text, str(path), ("hs_m", period, "probability_pct"))
        ratio = tp_over_tz(spectrum, gamma) if period == "tz_s" else 1.0
        tp = [ratio * r[period] for r in rows]
        return SeaStateTable(
            name=Path(path).stem,
            kind="scatter",
            labels=tuple(
                f"Hs {r['hs_m']:g} m, {period[:2].capitalize()} {r[period]:g} s" for r in rows
            ),
            hs_min=[r["hs_m"] for r in rows],
            hs_max=[r["hs_m"] for r in rows],
            tp=tp,
            occurrence_pct=[r["probability_pct"] for r in rows],
            source=str(path)
            + (f" (Tz x {ratio:.4f}: {spectrum}, gamma {gamma:g})" if period == "tz_s" else ""),
        )
    return bins_from_text(text, Path(path).stem, str(path))


def tp_over_tz(spectrum: str = "jonswap", gamma: float = 3.3) -> float:
    """T_p / T_z of the implemented spectrum (``spectra.spectrum``) from its moments, T_z =
    2 pi sqrt(m0 / m2): m0, m2 by quadrature up to 40 w_p, the w^-5 tail beyond in closed
    form (its m2 is S(w_max) w_max^3 / 2). Pierson-Moskowitz gives 1.4077 (``pm_tp_over_tz``,
    closed form); JONSWAP with gamma 3.3 gives 1.2863. A ratio, independent of Hs and Tp."""
    tp = 10.0
    wp = 2 * math.pi / tp
    w = np.concatenate(
        [np.linspace(0.2 * wp, 3 * wp, 40001), np.linspace(3 * wp, 40 * wp, 40001)[1:]]
    )
    s = spectra.spectrum(spectrum, w, 1.0, tp, gamma)
    w_max = w[-1]
    m0 = spectra.moment(w, s, 0) + s[-1] * w_max / 4
    m2 = spectra.moment(w, s, 2) + s[-1] * w_max**3 / 2
    return tp / float(zero_crossing_period(m0, m2))


#: How a bin's occurrence is spread over its Tp range (``spread``): ASSUMPTION, a lognormal
#: Tp with the table's 5th and 95th percentiles at the range's ends (the published tables give
#: only those and the most probable period).
SPREAD_Z95 = float(ndtri(0.95))


def spread(table: SeaStateTable, hs_cells: int = 8, tp_cells: int = 41) -> SeaStateTable:
    """A bins table with Tp ranges as a scatter diagram: each bin's occurrence spread evenly
    over ``hs_cells`` Hs sub-bands (the bins' own assumption, ``workable_fraction``) and over
    ``tp_cells`` periods by a lognormal through its 5th and 95th percentiles (``SPREAD_Z95``,
    ASSUMPTION), each cell at its Hs band's top (a cell counts when all of it is workable)."""
    require(
        table.kind == "bins" and table.tp_range is not None,
        f"{table.name}: spread",
        "a bins table with tp_min_s and tp_max_s",
        table.kind,
    )
    labels, hs, tp, occ = [], [], [], []
    for r in range(len(table.labels)):
        lo, hi = np.log(table.tp_range[r])
        mu, sd = 0.5 * (lo + hi), (hi - lo) / (2 * SPREAD_Z95)
        edges = np.linspace(mu - 3 * sd, mu + 3 * sd, tp_cells + 1)
        cdf = ndtr((edges - mu) / sd)
        weight = np.diff(cdf) / (cdf[-1] - cdf[0])
        centres = np.exp(0.5 * (edges[1:] + edges[:-1]))
        tops = np.linspace(table.hs_min[r], table.hs_max[r], hs_cells + 1)[1:]
        for top in tops:
            for t, wgt in zip(centres, weight, strict=True):
                labels.append(f"{table.labels[r]}: Hs {top:.3g} m, Tp {t:.3g} s")
                hs.append(top)
                tp.append(t)
                occ.append(table.occurrence_pct[r] * wgt / hs_cells)
    return SeaStateTable(
        name=f"{table.name}_spread",
        kind="scatter",
        labels=tuple(labels),
        hs_min=hs,
        hs_max=hs,
        tp=tp,
        occurrence_pct=occ,
        source=f"{table.source}, each bin spread over its Tp range (lognormal, ASSUMPTION)",
    )


#: Gauss-Hermite's three points and weights (a standard normal's): exact for its moments up
#: to the fifth, so three periods of a lognormal stand for all of its spread.
HERMITE3 = ((-math.sqrt(3.0), 1.0 / 6.0), (0.0, 2.0 / 3.0), (math.sqrt(3.0), 1.0 / 6.0))


def period_points(table: SeaStateTable, row: int) -> tuple:
    """((Tp, weight), ...): three peak periods [s] and their weights that stand for the Tp
    spread of the bins table's ``row``, the lognormal of ``spread`` (through the row's 5th and
    95th percentile periods, ASSUMPTION) at Gauss-Hermite's three points (``HERMITE3``); a
    table without Tp ranges, its one period with weight 1."""
    if table.tp_range is None:
        return ((float(table.tp[row]), 1.0),)
    lo, hi = np.log(table.tp_range[row])
    mu, sd = 0.5 * (lo + hi), (hi - lo) / (2 * SPREAD_Z95)
    return tuple((float(np.exp(mu + z * sd)), w) for z, w in HERMITE3)


def periods_outside(table: SeaStateTable, lo: float, hi: float, tp_cells: int = 41):
    """The share of the table's time at peak periods outside [``lo``, ``hi``] (a study grid's),
    and the cells it was counted on: a bins table with Tp ranges spread over its periods
    (``spread``), any other table's own cells. The one count for the study's evaluation
    (``spread_outside_pct``) and its warning (``advice.grid_coverage``)."""
    cells = (
        spread(table, tp_cells=tp_cells)
        if table.kind == "bins" and table.tp_range is not None
        else table
    )
    occ = np.asarray(cells.occurrence_pct, dtype=float)
    tp = np.asarray(cells.tp, dtype=float)
    outside = (tp < lo - 1e-9) | (tp > hi + 1e-9)
    return float(np.sum(occ[outside]) / np.sum(occ)), cells


def pm_tp_over_tz() -> float:
    """T_p / T_z of the Pierson-Moskowitz spectrum S ~ w^-5 exp(-5/4 (w_p / w)^4): its
    moments are m_n = B^((n - 4) / 4) Gamma((4 - n) / 4) / 4 with B = 5/4 w_p^4, so
    T_z = 2 pi sqrt(m0 / m2) = T_p (5 pi / 4)^(-1/4) and T_p / T_z = (5 pi / 4)^(1/4) = 1.4077
    (tested against the moments of ``spectra.pierson_moskowitz``)."""
    return (5.0 * math.pi / 4.0) ** 0.25


#: DNV-RP-H103's steepness bound's constant: T_z >= 8.9 sqrt(Hs / g).
DNV_STEEPNESS = 8.9


def steepness_limit_hs(tp) -> np.ndarray:
    """The largest Hs [m] DNV-RP-H103 allows at the peak period ``tp`` [s]:
    T_z >= 8.9 sqrt(Hs / g), T_z from Tp by the Pierson-Moskowitz ratio (``pm_tp_over_tz``).
    A steeper sea breaks."""
    from cranedrake.seas.waves import G

    tz = np.asarray(tp, dtype=float) / pm_tp_over_tz()
    return G * (tz / DNV_STEEPNESS) ** 2


#: Thesis Table 1.1 (Pierson-Moskowitz): sea state, significant height [ft] (low, high),
#: average period [s] (low, high). Sea state 0's "< 0.5 ft" is read as 0-0.5 ft.
TABLE_1_1 = (
    (0, (0.0, 0.5), (0.5, 1.0)),
    (1, (0.5, 1.0), (1.5, 2.0)),
    (2, (1.5, 3.0), (2.5, 3.5)),
    (3, (3.5, 5.0), (3.5, 4.5)),
    (4, (6.0, 7.5), (5.0, 5.5)),
    (5, (8.0, 12.0), (5.5, 7.0)),
)


def thesis_table_1_1() -> SeaStateTable:
    """Thesis Table 1.1 in SI, T_p = (T_p / T_z) times the middle of its average-period range
    (module docstring); no occurrences."""
    ratio = pm_tp_over_tz()
    return SeaStateTable(
        name="thesis_table_1_1",
        kind="bins",
        labels=tuple(str(s) for s, _, _ in TABLE_1_1),
        hs_min=[ft(h[0]) for _, h, _ in TABLE_1_1],
        hs_max=[ft(h[1]) for _, h, _ in TABLE_1_1],
        tp=[ratio * 0.5 * (t[0] + t[1]) for _, _, t in TABLE_1_1],
        occurrence_pct=None,
        source="thesis Table 1.1 (Pierson-Moskowitz; average period read as T_z)",
    )


BUILTIN = {"north_atlantic": north_atlantic, "thesis_table_1_1": thesis_table_1_1}
