"""
A small operability study
=========================

Which seas can the T-ACS crane work in, uncontrolled and with the thesis's gains? A study
small enough to run here: beam seas, two peak periods, Hs up to 1 m, two seeds, 200 s
after a warm-up. The full default study is ``studies/tacs_operability.yaml``
(``cranedrake operability``).
"""

import math
import tempfile

import matplotlib.pyplot as plt
import numpy as np
import yaml

from cranedrake.operability import run_operability
from cranedrake.operability.file import parse_study

study = parse_study(
    yaml.safe_load("""
name: gallery
crane: {preset: tacs1, damping_per_s: 0.001}
grid:
  hs_step_m: 0.25
  hs_max_m: 1.0
  tp_s: {from_s: 7.5, to_s: 10, step_s: 2.5}
  headings_deg: [90]
  components: 80
duration_s: 200
warmup_s: 100
seeds: 2
sample_period_s: 0.05
controllers:
  - {name: uncontrolled, type: none}
  - {name: thesis, type: delayed_feedback, gain: 0.05, delay_s: 2.5}
criteria:
  significant_swing_deg: [2, 5]
  luff_rate_rad_s: 0.05
"""),
    "gallery",
)
with tempfile.TemporaryDirectory() as folder:
    result = run_operability(study, folder)
ev = result.evaluation
print(
    "limiting Hs at 5 deg [m], per Tp:",
    {c.name: ev.limiting_hs[i, 1, 0].tolist() for i, c in enumerate(study.controllers)},
)

# %%
# The mean significant swing per sea state, against the 5 deg criterion.
sig = np.degrees(result.column("significant_theta").mean(axis=3))  # (C, J, I, Hs)
fig, ax = plt.subplots(figsize=(7, 4), constrained_layout=True)
for c, ctrl in enumerate(study.controllers):
    for i, tp in enumerate(study.grid.tp):
        ax.plot(
            study.grid.hs,
            sig[c, 0, i],
            marker="o",
            linestyle="-" if i == 0 else "--",
            color=f"C{c}",
            label=f"{ctrl.name}, Tp {tp:g} s",
        )
ax.axhline(5.0, color="k", linewidth=0.8)
ax.set_xlabel("Hs [m]")
ax.set_ylabel("significant swing [deg]")
ax.legend()
plt.show()
print(f"{math.prod(study.shape)} runs")
