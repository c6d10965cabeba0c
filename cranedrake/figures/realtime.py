"""Beyond the thesis: the controller as a real-time component (issue 29, in progress).

Hardware in the loop without hardware (``realtime.crane_loop.run_hil``): the T-ACS's
controller (the law k = 0.05, tau = 2.5 s, and the boom's PID) and the simulated crane, each
in its own simulator paced to real time, in two threads, over ``memq://``, on the thesis's
resonant motion:

* 20 s with the sensors every 5 ms and the commands every 10 ms (the law's sample period):
  the achieved real-time rate (the slower simulator's), the loop's latency (a command's
  publication less its sensor sample's time, median), the controller's period jitter
  (median and 99th percentile of |dt - 10 ms|), and the largest difference of the cable angle
  from the same crane run as one diagram, over its peak. (The 5 ms loop's figures, and the
  difference's shrinking with the latency, are docs/realtime.md's: measured with
  ``run_hil`` and tested in ``tests/test_realtime.py``.)
* the crane's sensors silent from 17 s to the end: the time from its last message to the
  controller's safe hold (``realtime.supervisor``'s watchdog, 4 sensor periods); the
  comparison with the one diagram is over the 17 s before.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from cranedrake import params
from cranedrake.builders.crane import BoomDrive, build_crane_diagram
from cranedrake.figures._common import FigureResult, Row, output_dir, save_figure, script_main
from cranedrake.realtime.crane_loop import run_hil

HORIZON = 20.0
#: The crane's sensors fall silent from here to the end: the watchdog's figure.
SILENT_FROM = 17.0


def run(out="results") -> FigureResult:
    crane, law = params.tacs1(), params.TACS_CONTROL
    motion = params.tacs1_resonant_motion(crane)
    ref = build_crane_diagram(crane, motion, law, BoomDrive.PID, log_period=0.005).simulate(HORIZON)
    hil = run_hil(crane, motion, law, HORIZON, sensor_period=0.005, command_period=0.01,
                  silent=[(SILENT_FROM, HORIZON)])  # fmt: skip
    before = ref.t < SILENT_FROM  # the one diagram has no silence
    peak = float(np.max(np.abs(ref.theta[before])))
    diff = float(np.max(np.abs(np.interp(ref.t, hil.t, hil.theta) - ref.theta)[before]))
    hold_after = hil.hold_after(SILENT_FROM, 0.005)
    j10 = hil.jitter_ms(0.01)
    result = FigureResult("realtime", "the controller in real time, against a simulated crane",
                          HORIZON)  # fmt: skip
    result.rows = [
        Row("rate_achieved", min(hil.rate_achieved.values()), "", note="the slower simulator"),
        Row("latency_ms", float(np.median(hil.latency)) * 1e3, "ms",
            note="a command's publication less its sensor sample's time, median"),  # fmt: skip
        Row("jitter_p99_ms", j10["p99"], "ms", note="|dt - 10 ms|, 99th percentile",
            path=("jitter_p99_ms",)),  # fmt: skip
        Row("jitter_median_ms", j10["median"], "ms", note="|dt - 10 ms|, median"),
        Row("hil_vs_diagram_peak_rel_diff", diff / peak, "",
            note="the largest difference of theta over its peak, 5 ms sensors, 10 ms "
            f"commands, before {SILENT_FROM:g} s"),
        Row("watchdog_hold_after_s", hold_after, "s",
            note=f"the crane's last sensor message before its silence from {SILENT_FROM:g} s "
            "to the controller's safe hold: 4 sensor periods of silence counted from the tick "
            "that saw it, then the next 10 ms tick"),
    ]  # fmt: skip
    fig, axes = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    axes[0].plot(ref.t, np.degrees(ref.theta), lw=1.0, label="one diagram")
    axes[0].plot(hil.t, np.degrees(hil.theta), "--", lw=1.0, label="controller over LCM")
    axes[0].set_ylabel("theta [deg]")
    axes[0].legend()
    axes[1].plot(ref.t, np.degrees(np.interp(ref.t, hil.t, hil.theta) - ref.theta), lw=0.8)
    axes[1].set_ylabel("difference [deg]")
    axes[1].set_xlabel("t [s]")
    for ax in axes:
        ax.grid(alpha=0.3)
    fig.suptitle("Hardware in the loop without hardware: the T-ACS, 5 ms sensors, 10 ms commands")
    arrays = {"t": ref.t, "theta_diagram": ref.theta,
              "theta_hil": np.interp(ref.t, hil.t, hil.theta)}  # fmt: skip
    save_figure(fig, output_dir(out), "realtime", result, arrays)
    return result


main = script_main(run, __doc__)
