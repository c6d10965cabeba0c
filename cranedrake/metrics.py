"""Measures of a history: peak, the significant amplitude, reduction, peak-to-peak, envelope,
settling, log decrement.

**The significant amplitude is 2 sigma**, one definition with three entry points: from the
samples (``significant``), from the running sums a compiled lane keeps (``significant_from_sums``,
registered with numba), and from a variance (``significant_from_variance``: a spectrum's m0, the
linear companion's sum over components).
"""

from __future__ import annotations

import math

import numpy as np


def _series(t, x):
    t = np.asarray(t, dtype=float)
    x = np.asarray(x, dtype=float)
    if t.ndim != 1 or t.shape != x.shape:
        raise ValueError(f"t and x must be 1-D arrays of equal length; got {t.shape} and {x.shape}")
    if t.size < 2 or not np.all(np.diff(t) > 0):
        raise ValueError("t must hold at least two strictly increasing sample times")
    return t, x


def peak(x) -> float:
    """Largest |x|."""
    x = np.asarray(x, dtype=float)
    if x.size == 0:
        raise ValueError("peak of an empty series")
    return float(np.max(np.abs(x)))


def significant(x) -> float:
    """The significant amplitude of a sampled history, 2 sigma: twice its standard deviation
    about its mean (``np.std``, two-pass)."""
    x = np.asarray(x, dtype=float)
    if x.size == 0:
        raise ValueError("significant amplitude of an empty series")
    return float(2.0 * np.std(x))


#: ASSUMPTION: the start-up left out of a run's statistics in an irregular sea [s] (a
#: scenario's default ``statistics_from_s`` with a sea state or a measured record, and the
#: reproduced sea-state-4 figures'). A run starts at rest; the T-ACS's controlled loop decays at
#: about 0.016 1/s (eq 5.6), so its start-up is under 1 % of its size after 300 s.
SEA_STATISTICS_FROM = 300.0


def window(t, start: float = 0.0) -> np.ndarray:
    """The samples t >= ``start`` [s] that every run's statistics are taken over (a scenario's
    ``statistics_from_s``, the reproduced sea-state-4 figures'), the whole record when it
    stopped before ``start`` (at a strike)."""
    inside = np.asarray(t) >= start
    return inside if inside.any() else np.ones_like(inside)


def significant_from_sums(total, total_sq, count):
    """The significant amplitude, 2 sigma, from a history's running sums: its sum, its sum of
    squares and its count (the lanes' statistics; plain arithmetic, compiled by numba)."""
    mean = total / count
    return 2.0 * math.sqrt(max(total_sq / count - mean * mean, 0.0))


def significant_from_variance(variance):
    """The significant amplitude, 2 sigma, of a zero-mean process of the given variance (a
    spectrum's m0 or the linear companion's sum of |H|^2 S dw); arrays too."""
    return 2.0 * np.sqrt(variance)


def reduction_pct(reference: float, reduced: float) -> float:
    """Percentage by which ``reduced`` is below ``reference``: 100 (1 - reduced / reference)."""
    if not reference > 0:
        raise ValueError(f"reference must be > 0; got {reference!r}")
    return 100.0 * (1.0 - reduced / reference)


def peak_to_peak(t, x, t_start: float = -np.inf) -> float:
    """max(x) - min(x) over t >= t_start."""
    t, x = _series(t, x)
    sel = x[t >= t_start]
    if sel.size == 0:
        raise ValueError(f"no samples at or after t_start = {t_start}")
    return float(np.ptp(sel))


def envelope(t, x, period: float):
    """Forward envelope: E(t_i) = max |x| over [t_i, t_i + period).

    Returns (t_env, E) for the samples whose window lies wholly inside the record.
    """
    t, x = _series(t, x)
    if not period > 0:
        raise ValueError(f"period must be > 0 s; got {period!r}")
    dt = np.median(np.diff(t))
    w = max(1, int(round(period / dt)))
    if w > t.size:
        raise ValueError(
            f"record ({t[-1] - t[0]:.4g} s) is shorter than one period ({period:.4g} s)"
        )
    windows = np.lib.stride_tricks.sliding_window_view(np.abs(x), w)
    return t[: windows.shape[0]], windows.max(axis=1)


def settling(
    t,
    x,
    period: float,
    final_periods: float = 5.0,
    factor: float = 2.0,
    floor_fraction: float = 0.01,
) -> dict:
    """When the envelope of x comes to stay within ``factor`` times its final steady amplitude.

    The final amplitude A_f is max |x| over the last ``final_periods`` periods. The threshold
    is max(factor A_f, floor_fraction E_0), E_0 the envelope at the start: the floor only
    matters when the response decays to (nearly) nothing, as with an ideal boom that
    cancels the forcing, where "twice the final amplitude" would shrink with the horizon.

    Returns a dict: ``settle_time_s``, ``settle_periods`` (settle_time / period),
    ``final_amplitude``, ``threshold``, ``initial_envelope``.
    """
    t, x = _series(t, x)
    if t[-1] - t[0] < (final_periods + 1) * period:
        raise ValueError(
            f"record ({t[-1] - t[0]:.4g} s) must span more than final_periods + 1 "
            f"= {final_periods + 1:g} periods of {period:.4g} s"
        )
    final = peak(x[t >= t[-1] - final_periods * period])
    te, env = envelope(t, x, period)
    threshold = max(factor * final, floor_fraction * env[0])
    above = np.nonzero(env > threshold)[0]
    if above.size == 0:
        t_settle = t[0]
    elif above[-1] + 1 < te.size:
        t_settle = te[above[-1] + 1]
    else:
        t_settle = np.inf
    t_settle = float(t_settle - t[0])
    return {
        "settle_time_s": t_settle,
        "settle_periods": t_settle / period,
        "final_amplitude": final,
        "threshold": float(threshold),
        "initial_envelope": float(env[0]),
    }


def log_decrement(t, x, period_guess: float | None = None) -> dict:
    """Logarithmic decrement of a free decaying oscillation from its successive positive peaks.

    Returns ``delta`` (mean ln(x_i / x_{i+1})), the implied decay rate ``sigma`` = delta / T_d
    [1/s], the damped period ``period`` [s] and the damping ratio ``zeta``.
    """
    t, x = _series(t, x)
    inner = (x[1:-1] > x[:-2]) & (x[1:-1] >= x[2:]) & (x[1:-1] > 0)
    idx = np.nonzero(inner)[0] + 1
    if idx.size < 3:
        raise ValueError("need at least three positive peaks for a logarithmic decrement")
    # Parabolic refinement of each peak.
    tp, xp = [], []
    for i in idx:
        y0, y1, y2 = x[i - 1], x[i], x[i + 1]
        den = y0 - 2 * y1 + y2
        shift = 0.5 * (y0 - y2) / den if den != 0 else 0.0
        tp.append(t[i] + shift * (t[i + 1] - t[i - 1]) / 2)
        xp.append(y1 - 0.25 * (y0 - y2) * shift)
    tp, xp = np.array(tp), np.array(xp)
    delta = float(np.mean(np.log(xp[:-1] / xp[1:])))
    period = float(np.mean(np.diff(tp)))
    zeta = delta / np.sqrt(4 * np.pi**2 + delta**2)
    return {"delta": delta, "sigma": delta / period, "period": period, "zeta": float(zeta)}
