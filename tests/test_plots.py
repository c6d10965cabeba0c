"""The response plot every ``simulate`` draws (``RunRecord.plot``): one panel per quantity
with its unit, angles in degrees, the significant amplitude it prints being the summary's."""

import math

import numpy as np
import pytest

from cranedrake.files.record import RunRecord


def _run(three_d=False):
    t = np.arange(0.0, 100.0, 0.1)
    signals = {
        "theta": 0.1 * np.sin(0.6 * t),
        "beta": 0.5 + 0.01 * np.sin(0.6 * t),
        "roll": 0.02 * np.sin(0.6 * t),
        "heave": 0.5 * np.sin(1.2 * t),
        "sway": 0.3 * np.sin(0.6 * t),
    }
    if three_d:
        signals |= {"phi": 0.05 * np.cos(0.6 * t), "sigma": 0.0 * t, "l": 27.0 + 0 * t}
    units = {k: ("m" if k in ("heave", "sway", "l") else "rad") for k in signals}
    return RunRecord(t=t, signals=signals, units=units, horizon=100.0)


@pytest.mark.parametrize("three_d", [False, True])
def test_the_response_plot_reads_in_degrees_with_units(three_d):
    run = _run(three_d)
    twin = _run(three_d)
    fig = run.plot(twin, title="case", statistics_from=20.0)
    labels = [ax.get_ylabel() for ax in fig.axes]
    assert labels[0] == "in-plane swing theta [deg]"
    assert all(label.endswith(("[deg]", "[m]")) for label in labels)
    assert ("out-of-plane swing phi_c [deg]" in labels) == three_d
    theta = fig.axes[0].get_lines()[1].get_ydata()
    np.testing.assert_allclose(theta, np.degrees(run.theta))  # the run in degrees
    w = run.t >= 20.0
    sig = math.degrees(2 * np.std(run.theta[w]))
    texts = " ".join(t.get_text() for t in fig.axes[0].texts)
    assert f"controlled {sig:.3g} deg" in texts and "t >= 20 s" in texts
    if three_d:  # the slew in the files' convention: 90 deg over the starboard side
        boom = fig.axes[2].get_lines()
        assert boom[1].get_label() == "slew (from the bow)"
        np.testing.assert_allclose(boom[1].get_ydata(), 90.0)
    assert fig._suptitle.get_text() == "case"


def test_the_sea_page_checks_the_sea_and_its_swing_spectrum_holds_its_variance():
    """(a) the realisation's Hs, 4 sigma of its surface, within 5 % of the asked; (c) the
    plotted swing spectrum [deg^2 s] integrates over w to the swing's variance [deg^2] in the
    statistics' window (Parseval: Welch's density in Hz, shown per rad/s)."""
    from cranedrake import params, seas
    from cranedrake.files.plots import plot_sea
    from cranedrake.seas.ship_motion import crane_motion

    sea = seas.SeaState(hs=2.0, tp=9.0, components=80, seed=2)
    crane = params.tacs1()
    motion = crane_motion(sea, seas.builtin("tacs1_proxy"), params.TACS_CRANE2_POSITION)
    t = np.arange(0.0, 1800.0, 0.05)
    theta = 0.05 * np.sin(0.6 * t) + 0.02 * np.sin(0.9 * t + 1.0)
    units = {"theta": "rad", "beta": "rad"}
    run = RunRecord(t=t, signals={"theta": theta, "beta": 0 * t}, units=units, horizon=1800.0)
    fig = plot_sea(sea, motion, crane, run, None, statistics_from=300.0)
    title = fig.axes[0].get_title()
    realised = float(title.split("asked, ")[1].split(" m realised")[0])
    assert realised == pytest.approx(2.0, rel=0.05)
    (line,) = fig.axes[2].get_lines()[:1]
    w, p = line.get_xdata(), line.get_ydata()
    variance = np.var(np.degrees(theta[t >= 300.0]))
    assert np.trapezoid(p, w) == pytest.approx(variance, rel=0.02)
