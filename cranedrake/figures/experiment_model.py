"""Beyond the thesis: the model that predicts the scale-model experiment, and the computed-
torque drive (``cranedrake.experiment_model``, ``systems.ComputedTorqueDrive``).

* The calibrated model (``experiment_model.CALIBRATED``, read off the calibration map of
  ``analysis/calibrate_experiment.py``) on Fig 6.6's run: its controlled peak and the boom's
  peak-to-peak over the run and over its second half, beside the experiment's 0.10 and 0.14
  rad.
* Fig 6.6's sensor study re-run on it: which single improvement helps the experiment most, a
  faster tilt sensor (100 samples/s, a fifth of the lag), a better motor (a quarter of the
  friction, no breakaway above it) or finer encoders (ten times the counts).
* The computed-torque drive: Fig 6.5's T-ACS run on ideal sensors (the peak reduction beside
  the PID's), and the scale model on the calibrated model's sensors beside the PID's.
"""

from __future__ import annotations

import math

from .. import params
from ..builders import BoomDrive, build_crane_diagram
from ..experiment_model import CALIBRATED, TARGET_BOOM_PP, TARGET_PEAK, outcome
from ..metrics import peak
from ._common import FigureResult, Row, output_dir, script_main

STUDY_HORIZON = 10.0  # s: the improvements compared on a shorter run


def improvements() -> dict:
    """The sensor study's cases on the calibrated model (module docstring)."""
    base = CALIBRATED.sensors()
    counts = 2 * math.pi / base.encoder_resolution
    return {
        "as_calibrated": base,
        "faster_tilt_sensor": CALIBRATED.sensors(
            tilt_sample_rate=100.0,
            tilt_lag=None if base.tilt_lag is None else base.tilt_lag / 5),
        "better_motor": CALIBRATED.sensors(friction=CALIBRATED.friction / 4,
                                           breakaway=CALIBRATED.friction / 4),
        "finer_encoders": CALIBRATED.sensors(encoder_resolution=2 * math.pi / (10 * counts)),
    }


def run(out="results") -> FigureResult:
    output_dir(out)
    fr = FigureResult("experiment_model", "the model that predicts the scale experiment; the "
                      "computed-torque drive", None)
    cal = outcome(CALIBRATED)
    fr.rows += [
        Row("peak_controlled_rad", cal["peak_rad"], "rad", thesis=TARGET_PEAK,
            note="calibrated model, Fig 6.6's 30 s"),
        Row("boom_pp_rad", cal["boom_pp_rad"], "rad", thesis=TARGET_BOOM_PP,
            note="over the whole run"),
        Row("boom_pp_steady_rad", cal["boom_pp_steady_rad"], "rad", thesis=TARGET_BOOM_PP,
            note="over the second half"),
    ]
    for name, value in CALIBRATED.__dict__.items():
        fr.rows.append(Row(f"calibrated_{name}", float(value), "", note="experiment_model."
                           "CALIBRATED (the calibration map)"))
    study = {name: outcome(CALIBRATED, STUDY_HORIZON, sensors=sensors)
             for name, sensors in improvements().items()}
    for name, res in study.items():
        fr.rows.append(Row(f"study_{name}_peak_rad", res["peak_rad"], "rad",
                           note=f"{STUDY_HORIZON:g} s"))
    best = min((r["peak_rad"], name) for name, r in study.items() if name != "as_calibrated")
    fr.rows.append(Row("study_best_improvement_peak_rad", best[0], "rad", note=best[1]))
    noisy_ct = outcome(CALIBRATED, STUDY_HORIZON, drive="computed_torque")
    noisy_pid = study["as_calibrated"]
    crane, law = params.tacs1(), params.TACS_CONTROL
    sea = params.tacs1_resonant_motion(crane)
    unc = peak(build_crane_diagram(crane, sea, None, BoomDrive.FIXED).simulate(600.0).theta)
    reduction = {d: 100.0 * (1 - peak(build_crane_diagram(crane, sea, law, d).simulate(
        600.0).theta) / unc) for d in (BoomDrive.PID, BoomDrive.COMPUTED_TORQUE)}
    fr.rows += [
        Row("ct_tacs_peak_reduction_pct", reduction[BoomDrive.COMPUTED_TORQUE], "%",
            note="Fig 6.5's 600 s, ideal sensors"),
        Row("pid_tacs_peak_reduction_pct", reduction[BoomDrive.PID], "%", thesis=98.8),
        Row("ct_scale_noisy_peak_rad", noisy_ct["peak_rad"], "rad",
            note="computed torque on the calibrated model's sensors"),
        Row("pid_scale_noisy_peak_rad", noisy_pid["peak_rad"], "rad", note="the PID there"),
    ]
    return fr


def computed_torque_rows(result: FigureResult) -> FigureResult:
    """The computed-torque rows under their own summary key ``computed_torque``."""
    keys = {"ct_tacs_peak_reduction_pct": "tacs_peak_reduction_pct",
            "pid_tacs_peak_reduction_pct": "tacs_peak_reduction_pct_pid",
            "ct_scale_noisy_peak_rad": "scale_noisy_peak_rad",
            "pid_scale_noisy_peak_rad": "scale_noisy_peak_rad_pid"}
    out = FigureResult("computed_torque", "the computed-torque boom drive (eq 5.15)", None)
    out.rows = [Row(keys[r.key], r.computed, r.unit, r.thesis, r.note) for r in result.rows
                if r.key in keys]
    result.rows = [r for r in result.rows if r.key not in keys]
    return out


def entries(out="results") -> list:
    """The reproduce entry: ``experiment_model.*`` and ``computed_torque.*``."""
    result = run(out)
    return [result, computed_torque_rows(result)]


main = script_main(entries, __doc__)
