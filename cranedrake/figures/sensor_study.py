"""Ideal against realistic sensors on the controlled scale model (k = 0.5, tau = 0.55 s).

Tests the thesis's explanation (ch 7) of why the experiment did worse than the simulation:
the 20 samples/s tilt sensor, the encoders' quantization and the boom motor's friction (the
dead zone), each alone, then all together, on the controlled amplitude.
"""

from __future__ import annotations

from .. import params
from ..metrics import peak, peak_to_peak
from ._common import FigureResult, Row, output_dir, plt, save_figure, script_main
from ._experiment import run_experiment

HORIZON = 30.0  # s

IDEAL = params.Sensors.ideal()
REAL = params.Sensors()
CASES = {
    "ideal": IDEAL,
    "tilt_20Hz": params.Sensors(REAL.tilt_sample_rate, None, 0.0),
    "quantized_encoders": params.Sensors(None, REAL.encoder_resolution, 0.0),
    "friction": params.Sensors(None, None, REAL.friction),
    "all": REAL,
}


def run(out="results", horizon: float = HORIZON) -> FigureResult:
    out = output_dir(out)
    runs = {name: run_experiment(horizon, controlled=True, sensors=s) for name, s in CASES.items()}
    result = FigureResult("sensor_study", "controlled amplitude: ideal vs realistic sensors",
                          horizon)
    late = {n: r.t >= horizon / 2 for n, r in runs.items()}
    for name, run_ in runs.items():
        result.rows.append(Row(f"steady_amplitude_{name}_rad", peak(run_.theta[late[name]]),
                               "rad", thesis=0.10 if name == "all" else None,
                               note="second half of the run"))
    for name, run_ in runs.items():
        result.rows.append(Row(f"boom_pp_{name}_rad", peak_to_peak(run_.t, run_.beta), "rad"))
    fig, ax = plt.subplots(figsize=(9, 4.5))
    for name, run_ in runs.items():
        ax.plot(run_.t, run_.theta, lw=0.8, label=name)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("cable angle theta [rad]")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper right", fontsize=8)
    ax.set_title("Controlled scale model: ideal and realistic sensors")
    save_figure(fig, out, "sensor_study", result)
    return result


main = script_main(run, __doc__)
