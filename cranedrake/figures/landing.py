"""Beyond the thesis: landing the cargo on a lighter and lifting it off again (issue 28;
``scenarios/tacs_landing_ss3.yaml``: the T-ACS, a barge alongside, beam seas), many times.

Per landing mode (naive, routine, routine_ahc) and sea state of Bales's North-Atlantic table
(``landing.study.table_seas``: each Hs at its band's most probable Tp, and at the three
periods of its Tp spread), ``SEEDS`` landings in
the landing lanes (``lanes.landing``) over the transfer's window:

* at sea states 3 and 4 (their mean Hs, 0.875 and 1.875 m): the impact velocity's most
  probable maximum over the attempts (the empirical 1 - 1/n quantile: the value the largest
  of n attempts most probably reaches), the re-hit probability after lift-off, and the snap
  load factor's most probable maximum (peak rope tension over the weight, against the DAF);
* over the Hs simulated: the share of safe transfers (``landing.study.TransferCriteria``),
  the limiting Hs of a transfer (95 % safe) and the percent of the North-Atlantic time a
  transfer is possible, without a swing criterion (``pct_transfer``) and with the swing
  studies' 5 deg (``pct_transfer_5deg``; the boom held: the swing no controller damps).
  The share at each Hs is over its sea state's Tp spread: the landings at the three
  periods that stand for it (``table_seas`` with ``period_spread``), weighted;
  ``pct_transfer_most_probable_tp`` is the same from the most probable Tp alone, for
  comparison;
* the same with the thesis's swing law on the luff while lowering and lifting
  (``SWING_SCENARIO``: k 0.3, tau 4 s, the ship's roll cancelled, the drive limited to 0.05
  rad/s): ``pct_transfer_swing_law`` and ``pct_transfer_5deg_swing_law``, and at sea states 3
  and 4 the approach swing's most probable maximum with the boom held and with the law
  (``approach_swing_mpm_*``), and the impact velocity's with the law;
* the contact's check: a container dropped flat 0.1 m on a still deck in the MultibodyPlant
  scene, its peak force against the energy balance (``drop_test_rel_err``);
* the reduced model against the MultibodyPlant scene on the same realisations
  (``builders.landing_multibody.compare_with_reduced``: a naive landing, to 1 s past the
  touchdown): the relative differences of the impact speed and the peak tension.
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from cranedrake.builders.landing_multibody import compare_with_reduced
from cranedrake.builders.landing_scene import corner_contact, drop_container
from cranedrake.figures._common import FigureResult, Row, output_dir, save_figure, script_main
from cranedrake.files.scenario import load_scenario
from cranedrake.landing import study
from cranedrake.params.landing import MODES
from cranedrake.physics.hoist import impact_peak_force
from cranedrake.seas.sea_tables import north_atlantic

#: The shipped scenario (the repository's ``scenarios/``, beside the package: an editable
#: install, as the README's).
SCENARIO = Path(__file__).resolve().parents[2] / "scenarios" / "tacs_landing_ss3.yaml"
#: The same landing with the swing law on the luff (its ``controller``: k 0.3, tau 4 s).
SWING_SCENARIO = SCENARIO.with_name("tacs_landing_ss3_swing_law.yaml")
#: The Hs simulated [m]: the bands' edges and sea states 3 and 4's means.
HS = (0.5, 0.875, 1.25, 1.875, 2.5)
SEA_STATES = {"ss3": 0.875, "ss4": 1.875}
#: Landings per mode and Hs.
SEEDS = 8


def mpm(values) -> float:
    """The most probable maximum of n attempts, as the empirical 1 - 1/n quantile."""
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    if v.size == 0:
        return math.nan
    return float(np.quantile(v, 1.0 - 1.0 / v.size)) if v.size > 1 else float(v[0])


def drop_test_rel_err(container) -> float:
    """The undamped flat drop's peak force against m g (1 + sqrt(1 + v^2 K / (m g^2)))."""
    c = replace(container, corner_dissipation=0.0)
    _, _, _, az, g = drop_container(c, 0.1, horizon=0.6)
    k, _ = corner_contact(c)
    want = impact_peak_force(c.mass, math.sqrt(2 * g * 0.1), 4 * k, g)
    return abs(c.mass * (np.max(az) + g) - want) / want


def run(out="results", seeds: int = SEEDS) -> FigureResult:
    setup = load_scenario(SCENARIO).landing
    table = north_atlantic()
    # the Hs at their bands' most probable Tp, then each at the three periods of its spread
    seas = study.table_seas(table, HS, setup.sea)
    spread = study.table_seas(table, HS, setup.sea, period_spread=True)
    weights = study.period_weights(table, True)
    criteria = study.TransferCriteria()
    rows = study.run_transfers(setup, seas + spread, seeds, MODES, criteria)
    summary = study.summarise(rows, len(seas))
    swing = replace(criteria, swing_limit_deg=5.0)
    result = FigureResult(
        "landing", "landing on a lighter and lifting off (beam seas, the T-ACS)",
        criteria.window_s,
    )  # fmt: skip
    r = result.rows
    for mode in MODES:
        for label, hs in SEA_STATES.items():
            mine = [x for x in rows if x["mode"] == mode and x["sea"] == HS.index(hs)]
            note = f"{len(mine)} landings, Hs {hs:g} m"
            r.append(Row(f"impact_velocity_mpm_{mode}_{label}",
                         mpm([x["impact_speed_m_s"] for x in mine]), "m/s", note=note,
                         path=("impact_velocity_mpm_m_s", mode, label)))  # fmt: skip
            r.append(Row(f"rehit_probability_{mode}_{label}",
                         float(np.mean([x["rehit"] for x in mine])), "", note=note,
                         path=("rehit_probability", mode, label)))  # fmt: skip
            r.append(Row(f"snap_load_factor_mpm_{mode}_{label}",
                         mpm([x["snap_load_factor"] for x in mine]), "", note=note + "; DAF "
                         f"{criteria.snap(setup.container):.2f}",
                         path=("snap_load_factor", mode, label)))  # fmt: skip
        for name, crit in (("pct_transfer", criteria), ("pct_transfer_5deg", swing)):
            cell = study.transfer_limit(rows, HS, table, crit, setup.container, mode,
                                        len(seas), weights)  # fmt: skip
            r.append(Row(f"{name}_{mode}", cell["pct_transfer"], "%",
                         note=f"limiting Hs {cell['limiting_hs_m']:.2f} m "
                         f"({crit.required:.0%} safe), over each sea state's Tp spread",
                         path=(name, mode)))  # fmt: skip
        cell = study.transfer_limit(rows, HS, table, criteria, setup.container, mode)
        r.append(Row(f"pct_transfer_most_probable_tp_{mode}", cell["pct_transfer"], "%",
                     note=f"limiting Hs {cell['limiting_hs_m']:.2f} m, each Hs at its band's "
                     "most probable Tp alone",
                     path=("pct_transfer_most_probable_tp", mode)))  # fmt: skip
    # the law at sea states 3 and 4's most probable Tp (their rows 0, 1), then the spread
    law = load_scenario(SWING_SCENARIO).landing
    at = [HS.index(hs) for hs in SEA_STATES.values()]
    law_rows = study.run_transfers(law, [seas[i] for i in at] + spread, seeds, MODES, criteria)
    for mode in MODES:
        for j, (label, hs) in enumerate(SEA_STATES.items()):
            note = f"{seeds} landings, Hs {hs:g} m"
            for tag, these, sea in (("held", rows, at[j]), ("swing_law", law_rows, j)):
                mine = [x for x in these if x["mode"] == mode and x["sea"] == sea]
                r.append(Row(f"approach_swing_mpm_{tag}_{mode}_{label}",
                             mpm([x["approach_swing_deg"] for x in mine]), "deg", note=note,
                             path=("approach_swing_mpm_deg", tag, mode, label)))  # fmt: skip
            mine = [x for x in law_rows if x["mode"] == mode and x["sea"] == j]
            r.append(Row(f"impact_velocity_mpm_swing_law_{mode}_{label}",
                         mpm([x["impact_speed_m_s"] for x in mine]), "m/s", note=note,
                         path=("impact_velocity_mpm_m_s", "swing_law", mode, label)))  # fmt: skip
        for name, crit in (("pct_transfer", criteria), ("pct_transfer_5deg", swing)):
            cell = study.transfer_limit(law_rows, HS, table, crit, law.container, mode,
                                        len(at), weights)  # fmt: skip
            r.append(Row(f"{name}_swing_law_{mode}", cell["pct_transfer"], "%",
                         note=f"limiting Hs {cell['limiting_hs_m']:.2f} m, the swing law on "
                         "the luff, over each sea state's Tp spread",
                         path=(f"{name}_swing_law", mode)))  # fmt: skip
    r.append(Row("drop_test_rel_err", drop_test_rel_err(setup.container), "",
                 note="MultibodyPlant, undamped flat drop of 0.1 m"))  # fmt: skip
    pairs = compare_with_reduced(setup, seeds=(1,))
    r.append(Row("reduced_vs_mbp_impact_rel_diff",
                 max(x["impact_speed_m_s_rel_diff"] for x in pairs), "",
                 note=f"seed {pairs[0]['seed']}: the lanes against the MultibodyPlant scene, "
                 "a naive landing"))  # fmt: skip
    r.append(Row("reduced_vs_mbp_peak_tension_rel_diff",
                 max(x["snap_load_factor_rel_diff"] for x in pairs), "",
                 note="the rope's peak tension up to 1 s after the touchdown"))  # fmt: skip
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for mode in MODES:
        axes[0].plot(HS, [summary[(i, mode)]["transfer_safe"] for i in range(len(HS))], "o-",
                     label=mode)  # fmt: skip
        axes[1].plot(HS, [summary[(i, mode)]["impact_p95_m_s"] for i in range(len(HS))], "o-",
                     label=mode)  # fmt: skip
    axes[0].axhline(criteria.required, color="k", lw=0.8, ls="--")
    axes[0].set_ylabel("share of safe transfers")
    axes[1].axhline(criteria.impact_limit, color="k", lw=0.8, ls="--")
    axes[1].set_ylabel("impact speed, 95th percentile [m/s]")
    for ax in axes:
        ax.set_xlabel("Hs [m] (North Atlantic Tp)")
        ax.grid(alpha=0.3)
        ax.legend()
    fig.suptitle(f"Landing and lift-off on a barge alongside, beam seas ({seeds} per point)")
    arrays = {
        "hs": np.asarray(HS),
        **{f"{mode}.transfer_safe": np.array([summary[(i, mode)]["transfer_safe"]
                                              for i in range(len(HS))]) for mode in MODES},
    }  # fmt: skip
    save_figure(fig, output_dir(out), "landing", result, arrays)
    return result


main = script_main(run, __doc__)
