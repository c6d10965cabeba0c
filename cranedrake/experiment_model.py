"""The model that should predict the scale-model experiment (Fig 6.6: the controlled swing
"bounded at approximately 0.10 rad", the boom moving "about 0.14 rad" peak-to-peak), and its
calibration over the values the thesis does not give.

The model is ``builders.build_scale_experiment`` with everything the thesis's conclusions
(ch 7) name: the 20 samples/s tilt sensor with its internal filter and noise, the quantized
encoders, the computer's held command at its 5 ms loop, the servo's torque lag and its cable
that only pulls, the rotor's inertia at the boom, and the motor's friction that sticks and
slips. Its unknowns (``Unknowns``), each within a range the hardware allows (``RANGES``):

* sliding friction at the boom, 0.5-4 N m: 2-17 % of the 23 N m that holds the boom up; the
  thesis calls the dead zone "significant";
* breakaway over sliding friction, 1.0-2.0: static-to-kinetic ratios of gearheads, pulleys
  and seals lie about 1.2-1.6;
* the servo's stiffness, the boom PID's triple pole over w0, 2-8 (the simulation used 5,
  ASSUMPTION): the thesis designed it "similar to" the platform's and gives no gains;
* the servo's torque bandwidth, 5-100 Hz: a brushless amplifier's current loop is faster, the
  cable and pulleys are not stiff;
* the tilt sensor's lag, 0-0.3 s: a 2000-era digital inclinometer with a 20 samples/s output
  (electrolytic or pendulous) filters with a time constant of 0.05-0.5 s;
* its noise, 0-0.1 deg per reading (typical resolutions).

``calibration_map`` runs the model over pairs of unknowns, the others at their nominal values
(``NOMINAL``): a map of the outcome, not a fit to one number. "Peak-to-peak" of the boom is
given over the whole run and over its second half (the steady state): the thesis does not
say which it measured.
"""

from __future__ import annotations

import itertools
import math
import multiprocessing
from concurrent.futures import ProcessPoolExecutor
from dataclasses import asdict, dataclass, replace

import numpy as np

from . import params
from .builders import build_scale_experiment
from .kinematics import UnreachableTipTarget
from .metrics import peak, peak_to_peak

#: The experiment's numbers (Fig 6.6, section 6.4).
TARGET_PEAK = 0.10  # rad, "bounded at approximately 0.10 rad"
TARGET_BOOM_PP = 0.14  # rad, "about 0.14 rad" peak-to-peak
#: How far from the targets a case still "reproduces" them (the thesis's "approximately",
#: "about"; ASSUMPTION: +-30 %).
TOLERANCE = 0.30
HORIZON = 30.0  # s, Fig 6.6's run


@dataclass(frozen=True)
class Unknowns:
    """The values the thesis does not give (module docstring)."""

    friction: float = 2.0  # N m at the boom, sliding
    breakaway_ratio: float = 1.3  # breakaway / sliding
    servo_pole: float = 5.0  # the boom PID's triple pole / w0
    servo_bandwidth_hz: float = 30.0
    tilt_lag: float = 0.1  # s
    tilt_noise_deg: float = 0.03

    def sensors(self, **changes) -> params.Sensors:
        kwargs = dict(friction=self.friction, breakaway=self.friction * self.breakaway_ratio,
                      tilt_lag=self.tilt_lag if self.tilt_lag > 0 else None,
                      tilt_noise=(math.radians(self.tilt_noise_deg) if self.tilt_noise_deg > 0
                                  else None), command_hold=True)
        kwargs.update(changes)
        return params.Sensors(**kwargs)

    def servo(self) -> params.BoomServo:
        return params.BoomServo(bandwidth_hz=self.servo_bandwidth_hz, pull_only=True,
                                reflected_inertia=REFLECTED_INERTIA)

    def crane(self) -> params.Crane:
        return params.scale_model(pole_over_omega0=self.servo_pole)


#: ASSUMPTION (``params.BoomServo``): a 1e-5 kg m^2 rotor through the 80:1 drive.
REFLECTED_INERTIA = 0.064
NOMINAL = Unknowns()
#: The ranges of the unknowns (module docstring), as (low, high).
RANGES = {"friction": (0.5, 4.0), "breakaway_ratio": (1.0, 2.0), "servo_pole": (2.0, 8.0),
          "servo_bandwidth_hz": (5.0, 100.0), "tilt_lag": (0.0, 0.3),
          "tilt_noise_deg": (0.0, 0.1)}
#: The calibrated model, read off the calibration map (analysis/calibrate_experiment.py, 4 x 4
#: per pair, 2026-12-15). Friction, sliding 0.5-4 N m and breakaway 1-2 times it, moves the
#: peak by less than 0.003 rad: it does not explain the experiment. Two corners reproduce
#: both numbers within 30 %: the tilt sensor's lag and noise at the top of their ranges
#: (0.3 s, 0.1 deg: peak 0.080 rad, boom 0.140 rad peak-to-peak), or a stiff servo (8 w0)
#: whose torque lags at 37 Hz, near its own stability limit (0.093, 0.156 rad; at 5 Hz it
#: loses the swing). The first is what the thesis's conclusions describe (the 20 samples/s
#: tilt sensor, "low resolution and noise"), so it is the calibration.
CALIBRATED = replace(NOMINAL, tilt_lag=0.3, tilt_noise_deg=0.1)
#: The pairs mapped by default.
PAIRS = (("friction", "breakaway_ratio"), ("tilt_lag", "tilt_noise_deg"),
         ("servo_pole", "servo_bandwidth_hz"))


def outcome(unknowns: Unknowns, horizon: float = HORIZON, sensors=None,
            drive: str = "pid") -> dict:
    """Fig 6.6's controlled run on the model (its sensors, or ``sensors``; the boom on its
    PID, or ``drive="computed_torque"``): the peak swing, the boom's peak-to-peak over the run
    and over its second half."""
    sensors = unknowns.sensors() if sensors is None else sensors
    handles = build_scale_experiment(unknowns.crane(), params.scale_model_resonant_motion(),
                                     params.SCALE_CONTROL, sensors, unknowns.servo(),
                                     drive=drive)
    run = handles.simulate(horizon)
    late = run.t >= horizon / 2  # empty if the cargo struck the boom before
    steady = late.sum() > 1
    return {"peak_rad": peak(run.theta),
            "steady_rad": peak(run.theta[late]) if steady else math.nan,
            "boom_pp_rad": peak_to_peak(run.t, run.beta),
            "boom_pp_steady_rad": (peak_to_peak(run.t[late], run.beta[late]) if steady
                                   else math.nan),
            "strike_time_s": run.strike_time}


def reproduces(result: dict, steady: bool = False) -> bool:
    """Both of Fig 6.6's numbers within ``TOLERANCE`` (boom peak-to-peak over the whole run,
    or over the steady state)."""
    pp = result["boom_pp_steady_rad" if steady else "boom_pp_rad"]
    return bool(abs(result["peak_rad"] / TARGET_PEAK - 1) <= TOLERANCE
            and abs(pp / TARGET_BOOM_PP - 1) <= TOLERANCE)


def _case(args):
    """One case of the map; a case whose law asks for a tip beyond the boom's reach (the swing
    grew until eq 5.4 could not be met) is an outcome too: NaN, with ``unreachable``."""
    unknowns, horizon = args
    try:  # a strike ends the run early: its outcome says when (strike_time_s)
        result = dict(outcome(unknowns, horizon), unreachable=False)
    except UnreachableTipTarget:
        result = {"peak_rad": math.nan, "steady_rad": math.nan, "boom_pp_rad": math.nan,
                  "boom_pp_steady_rad": math.nan, "strike_time_s": None, "unreachable": True}
    return asdict(unknowns), result


def grid(name: str, points: int) -> np.ndarray:
    lo, hi = RANGES[name]
    return np.linspace(lo, hi, points)


def calibration_map(pairs=PAIRS, points: int = 4, base: Unknowns = NOMINAL,
                    horizon: float = HORIZON, jobs: int = 2, progress=None) -> list:
    """Every case of each pair's ``points`` x ``points`` grid (the others at ``base``): a list
    of (unknowns as a dict, outcome), run on ``jobs`` processes."""
    cases = []
    for a, b in pairs:
        for va, vb in itertools.product(grid(a, points), grid(b, points)):
            cases.append(replace(base, **{a: float(va), b: float(vb)}))
    out = []
    ctx = multiprocessing.get_context("forkserver")
    with ProcessPoolExecutor(max_workers=jobs, mp_context=ctx) as pool:
        for i, item in enumerate(pool.map(_case, [(c, horizon) for c in cases])):
            out.append(item)
            if progress is not None:
                progress(i + 1, len(cases))
    return out
