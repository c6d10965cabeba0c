"""One record type for every simulation result: crane, platform and scale experiment.

A ``RunRecord`` holds named signals on one time base, each with its unit, plus what the run
reported about itself (the horizon asked, the integrator steps, a strike). Signals are read
as attributes (``run.theta``) or by name (``run["theta"]``); a vector signal (e.g. the three
leg angles) is a (k, n) array, a scalar signal an (n,) array.

``to_csv`` and ``to_npz`` write the whole record; ``summary`` gives the statistics every
crane run reports.
"""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from cranedrake.files.outputs import save_npz, write_text
from cranedrake.metrics import peak, significant, window
from cranedrake.params import require


@dataclass(frozen=True)
class Channel:
    """What one logger records: the names and units of its port's elements.

    ``names`` has one entry per element of the port, or a single name for the whole vector
    (then the record keeps it as one (k, n) signal, e.g. ``actual_legs``)."""

    names: tuple[str, ...]
    units: tuple[str, ...]

    def __post_init__(self):
        if len(self.names) != len(self.units):
            raise ValueError(
                f"a channel needs one unit per name; got {self.names} and {self.units}"
            )


#: The output period [s] of a run's CSV (reproduce's, and a scenario's ``outputs.csv_period_s``
#: default): ten samples a second, what a spreadsheet reads; the NPZ keeps every sample.
CSV_PERIOD = 0.1


@dataclass
class RunRecord:
    """Signals of one simulation on the time base ``t`` [s] (SI units, radians)."""

    t: np.ndarray
    signals: dict[str, np.ndarray]
    units: dict[str, str]
    horizon: float
    steps: int = 0  # integrator steps taken
    strike_time: float | None = None  # when the cargo struck the boom (the run stopped there)
    events: dict = field(default_factory=dict)  # other facts the run reports (named, SI)

    def __post_init__(self):
        n = np.shape(self.t)[0]
        for name, data in self.signals.items():
            if np.shape(data)[-1] != n:
                raise ValueError(
                    f"signal {name!r} has {np.shape(data)[-1]} samples; the time base has {n}"
                )
            if name not in self.units:
                raise ValueError(f"signal {name!r} has no unit")

    @classmethod
    def from_loggers(cls, loggers: dict, context, horizon: float, **kwargs) -> RunRecord:
        """The record of the loggers ``{key: (VectorLogSink, Channel)}`` in a finished
        simulation's ``context`` (they must share one publish period)."""
        t = None
        signals, units = {}, {}
        for logger, channel in loggers.values():
            log = logger.FindLog(context)
            times, data = log.sample_times(), log.data()
            if t is None:
                t = times.copy()
            elif times.shape != t.shape:
                raise ValueError("loggers of one record must share their publish period")
            if len(channel.names) == 1 and data.shape[0] > 1:
                signals[channel.names[0]] = data.copy()
                units[channel.names[0]] = channel.units[0]
                continue
            if data.shape[0] != len(channel.names):
                raise ValueError(
                    f"channel {channel.names} names {len(channel.names)} elements; "
                    f"its port has {data.shape[0]}"
                )
            for row, name, unit in zip(data, channel.names, channel.units):
                signals[name] = row.copy()
                units[name] = unit
        return cls(t=t, signals=signals, units=units, horizon=float(horizon), **kwargs)

    def __getattr__(self, name):
        signals = self.__dict__.get("signals")
        if signals is not None and name in signals:
            return signals[name]
        raise AttributeError(f"{type(self).__name__} has no signal or attribute {name!r}")

    def __getitem__(self, name: str) -> np.ndarray:
        return self.t if name == "t" else self.signals[name]

    def __contains__(self, name: str) -> bool:
        return name == "t" or name in self.signals

    def columns(self) -> dict[str, np.ndarray]:
        """Every signal as 1-D columns (``t`` first; a vector signal ``x`` as ``x_1`` ...)."""
        out = {"t": self.t}
        for name, data in self.signals.items():
            if np.ndim(data) == 1:
                out[name] = data
            else:
                for i, row in enumerate(data):
                    out[f"{name}_{i + 1}"] = row
        return out

    def column_units(self) -> dict[str, str]:
        units = {"t": "s"}
        for name, data in self.signals.items():
            if np.ndim(data) == 1:
                units[name] = self.units[name]
            else:
                units.update({f"{name}_{i + 1}": self.units[name] for i in range(len(data))})
        return units

    def rows_every(self, period: float | None) -> np.ndarray:
        """The indices of the samples a CSV at output ``period`` [s] keeps: the first sample at
        or after each multiple of ``period`` (every sample for None or a period at most the
        record's own)."""
        n = np.shape(self.t)[0]
        if period is None or n < 2:
            return np.arange(n)
        require(math.isfinite(period) and period > 0, "csv period", "> 0 [s]", period, "period")
        t = np.asarray(self.t, dtype=float)
        marks = np.arange(t[0], t[-1] + 0.5 * period, period)
        keep = np.unique(np.searchsorted(t, marks - 1e-9 * period))
        return keep[keep < n]

    def csv_text(self, period: float | None = None) -> str:
        """The record as CSV: a header ``name [unit]``, one row per sample, or per output
        ``period`` [s] (``rows_every``; the NPZ keeps every sample)."""
        cols, units = self.columns(), self.column_units()
        rows = self.rows_every(period)
        buffer = io.StringIO()
        writer = csv.writer(buffer, lineterminator="\n")
        writer.writerow([f"{k} [{units[k]}]" for k in cols])
        table = np.column_stack([np.asarray(v, dtype=float)[rows] for v in cols.values()])
        writer.writerows(table.tolist())  # repr of floats: exact
        return buffer.getvalue()

    def to_csv(self, path, period: float | None = None) -> Path:
        """Write the CSV (at output ``period`` [s], ``csv_text``) atomically
        (``outputs.atomic_write``)."""
        return write_text(path, self.csv_text(period))

    def arrays(self, prefix: str = "") -> dict[str, np.ndarray]:
        """``{prefix + name: array}`` of ``t`` and every signal, for ``np.savez``."""
        out = {f"{prefix}t": self.t}
        out.update({f"{prefix}{k}": v for k, v in self.signals.items()})
        return out

    def to_npz(self, path) -> Path:
        """Write the NPZ atomically (``outputs.atomic_write``)."""
        return save_npz(path, self.arrays())

    def plot(self, reference=None, title: str = "", label: str = "controlled", statistics_from=0.0):
        """The run's response plot (``files.plots.plot_run``: the swing in degrees with its
        uncontrolled twin ``reference``, the boom, the ship's motion at the crane, the
        statistics' window from ``statistics_from`` [s]); returns the matplotlib figure."""
        from cranedrake.files.plots import plot_run

        return plot_run(self, reference, title, label, statistics_from)

    def window(self, statistics_from: float = 0.0) -> np.ndarray:
        """The samples of the statistics' window (``metrics.window``)."""
        return window(self.t, statistics_from)

    def summary(self, statistics_from: float = 0.0) -> dict:
        """Statistics of a crane run over t >= ``statistics_from`` (a scenario's
        ``statistics_from_s``: the one window of ``simulate``, the report and reproduce):
        peak, significant (2 sigma) and RMS cable angle, the boom's travel and peak rate; the
        horizon, and the strike time when the cargo struck the boom; for the 3-D crane also
        the out-of-plane angle's and the slew's."""
        w = self.window(statistics_from)
        out = {
            "peak_cable_angle_rad": peak(self.theta[w]),
            "significant_cable_angle_rad": significant(self.theta[w]),
            "rms_cable_angle_rad": float(np.sqrt(np.mean(self.theta[w] ** 2))),
            "boom_travel_rad": float(np.ptp(self.beta[w])),
            "boom_peak_rate_rad_s": peak(self.beta_dot[w]),
            "horizon_s": float(self.horizon),
            "simulated_to_s": float(self.t[-1]),
            "statistics_from_s": float(statistics_from),
        }
        if "phi" in self.signals:  # the crane in three dimensions
            out.update(
                {
                    "peak_out_of_plane_angle_rad": peak(self.phi[w]),
                    "significant_out_of_plane_angle_rad": significant(self.phi[w]),
                    "rms_out_of_plane_angle_rad": float(np.sqrt(np.mean(self.phi[w] ** 2))),
                    "slew_travel_rad": float(np.ptp(self.sigma[w])),
                    "slew_peak_rate_rad_s": peak(self.sigma_dot[w]),
                }
            )
        if self.strike_time is not None:
            out["strike_time_s"] = float(self.strike_time)
        out.update(self.events)
        return out
