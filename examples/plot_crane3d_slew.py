"""
The crane in three dimensions: a slewed boom in an oblique sea
==============================================================

The T-ACS boom slewed 45 deg, roll and pitch 1 deg at the pendulum's frequency a quarter
period apart, heave 1 ft at twice it; uncontrolled, and with the luff and slew laws on
(``scenarios/tacs_3d_oblique_slew.yaml`` without its operator moves, 120 s).
"""

from dataclasses import replace
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from cranedrake.files.scenario import load_scenario
from cranedrake.files.simulate import run_once

root = Path(__file__).resolve().parent.parent if "__file__" in globals() else Path.cwd().parent
scenario = replace(
    load_scenario(root / "scenarios" / "tacs_3d_oblique_slew.yaml"), horizon=120.0, operator=None
)
controlled = run_once(scenario)
uncontrolled = run_once(scenario.uncontrolled())
for name, run in (("uncontrolled", uncontrolled), ("both laws", controlled)):
    print(
        f"{name}: in-plane peak {np.degrees(np.max(np.abs(run.theta))):.2f} deg, "
        f"out-of-plane peak {np.degrees(np.max(np.abs(run.phi))):.2f} deg"
    )

# %%
fig, axes = plt.subplots(2, 1, figsize=(8, 5), sharex=True, constrained_layout=True)
for ax, key, label in (
    (axes[0], "theta", "in-plane [deg]"),
    (axes[1], "phi", "out-of-plane [deg]"),
):
    ax.plot(
        uncontrolled.t,
        np.degrees(getattr(uncontrolled, key)),
        "--",
        color="0.5",
        label="uncontrolled",
    )
    ax.plot(controlled.t, np.degrees(getattr(controlled, key)), color="C0", label="both laws")
    ax.set_ylabel(label)
axes[0].legend(loc="upper left")
axes[1].set_xlabel("time [s]")
plt.show()
