"""
A scenario run: the thesis's controlled T-ACS crane (Fig 6.5)
=============================================================

Load the shipped scenario ``scenarios/tacs_fig6_5_controlled.yaml`` (roll 1 deg at the
pendulum's frequency, heave 1 ft at twice it, k = 0.05, tau = 2.5 s, the boom on its PID),
shorten it to 300 s, and run it beside its uncontrolled twin, as ``cranedrake simulate`` does.
"""

from dataclasses import replace
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from cranedrake.files.scenario import load_scenario
from cranedrake.files.simulate import run_once, summarize

root = Path(__file__).resolve().parent.parent if "__file__" in globals() else Path.cwd().parent
scenario = replace(load_scenario(root / "scenarios" / "tacs_fig6_5_controlled.yaml"), horizon=300.0)
controlled = run_once(scenario)
uncontrolled = run_once(scenario.uncontrolled())
summary = summarize(controlled, uncontrolled)
print(
    f"peak swing: uncontrolled {np.degrees(summary['uncontrolled_peak_cable_angle_rad']):.2f}"
    f" deg, controlled {np.degrees(summary['peak_cable_angle_rad']):.3f} deg "
    f"({summary['peak_reduction_pct']:.1f} % less)"
)

# %%
# The cable angle of both runs, and the boom's luff angle under control.
fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(8, 5), sharex=True, constrained_layout=True)
ax1.plot(uncontrolled.t, np.degrees(uncontrolled.theta), "--", color="0.5", label="uncontrolled")
ax1.plot(controlled.t, np.degrees(controlled.theta), color="C0", label="controlled")
ax1.set_ylabel("cable angle [deg]")
ax1.legend(loc="upper left")
ax2.plot(controlled.t, np.degrees(controlled.beta), color="C1")
ax2.set_ylabel("luff angle [deg]")
ax2.set_xlabel("time [s]")
plt.show()
