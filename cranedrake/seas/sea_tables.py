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

from cranedrake.files.yaml_strict import MAX_FILE_BYTES
from cranedrake.params import require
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


def _rows(text: str, source: str, columns: tuple) -> list[dict]:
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
                out[c] = float(value) if c != "sea_state" else value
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
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"sea-state table {path}: not a file")
    with path.open("rb") as f:
        data = f.read(MAX_FILE_BYTES + 1)
    if len(data) > MAX_FILE_BYTES:
        raise ValueError(f"sea-state table {path}: larger than {MAX_FILE_BYTES} bytes")
    return data.decode("utf-8", errors="replace")


def bins_from_text(text: str, name: str, source: str = "") -> SeaStateTable:
    rows = _rows(text, source or name, BIN_COLUMNS)
    return SeaStateTable(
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


def from_csv(path) -> SeaStateTable:
    """A user's table: bins (the package file's columns) or an Hs-Tp scatter diagram
    (``hs_m, tp_s, probability_pct``), told apart by the header."""
    text = _read(path)
    header = next(
        (line for line in text.splitlines() if line.strip() and not line.startswith("#")), ""
    )
    names = {h.strip() for h in header.split(",")}
    if "hs_m" in names:
        rows = _rows(text, str(path), SCATTER_COLUMNS)
        return SeaStateTable(
            name=Path(path).stem,
            kind="scatter",
            labels=tuple(f"Hs {r['hs_m']:g} m, Tp {r['tp_s']:g} s" for r in rows),
            hs_min=[r["hs_m"] for r in rows],
            hs_max=[r["hs_m"] for r in rows],
            tp=[r["tp_s"] for r in rows],
            occurrence_pct=[r["probability_pct"] for r in rows],
            source=str(path),
        )
    return bins_from_text(text, Path(path).stem, str(path))


def pm_tp_over_tz() -> float:
    """T_p / T_z of the Pierson-Moskowitz spectrum S ~ w^-5 exp(-5/4 (w_p / w)^4): its
    moments are m_n = B^((n - 4) / 4) Gamma((4 - n) / 4) / 4 with B = 5/4 w_p^4, so
    T_z = 2 pi sqrt(m0 / m2) = T_p (5 pi / 4)^(-1/4) and T_p / T_z = (5 pi / 4)^(1/4) = 1.4077
    (tested against the moments of ``spectra.pierson_moskowitz``)."""
    return (5.0 * math.pi / 4.0) ** 0.25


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
