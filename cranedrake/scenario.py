"""Scenario files: a user's own ship motion, crane, cable, controller, sensors and horizon, in
YAML, loaded strictly into the parameter dataclasses.

A missing field, a wrong type, an unknown key or a value out of range raises one
``ScenarioError`` that names the field (as a dotted path) and what is allowed. Units are in
the key names (``_m``, ``_deg``, ``_hz``, ``_s``); inside, everything is SI as elsewhere.

    name: my_case                      # required, used for output file names
    crane:
      preset: tacs1                    # tacs1 | scale_model (required)
      cable_length_m: 27.1             # optional overrides of the preset
      damping_per_s: 0.0
      cargo_mass_kg: 20321
      luff_angle_deg: 30
      boom_mass_kg: 12000
      pid_pole_over_omega0: 5
    sea:                               # either `resonant` or explicit harmonics
      resonant: {detuning: 0.0}        # roll 1 deg at f0, heave (1 ft T-ACS, 0.5 in model) at 2 f0
      roll:  {amplitude_deg: 1.0, frequency_hz: 0.096, phase_deg: 0}
      pitch: {amplitude_deg: 0.0, frequency_hz: 0.0}
      heave: {amplitude_m: 0.3048, frequency_hz: 0.19}
      sway:  {amplitude_m: 0.0, frequency_hz: 0.0}
    controller:
      type: delayed_feedback           # none | delayed_feedback
      gain: 0.05                       # k, |k| < 1
      delay_s: 2.5                     # tau, a whole number of sample periods
      sample_period_s: 0.01
    boom: pid                          # fixed | ideal | pid (default: pid if controlled)
    platform: false                    # true: the scale model on the ship-motion platform
    sensors:                           # with platform: true (null: ideal)
      tilt_sample_rate_hz: 20
      encoder_counts_per_rev: 4000
      friction_Nm: 2.0
    horizon_s: 600
    initial_cable_angle_deg: 0
    outputs: {csv: true, npz: true, figures: true}
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from . import params
from .diagrams import BoomDrive
from .units import deg


class ScenarioError(ValueError):
    """A malformed scenario file; the message names the field and what is allowed."""


_REQUIRED = object()


def _is_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


class _Section:
    """One mapping of the file; tracks which keys were read so unknown ones are reported."""

    def __init__(self, data, path: str):
        if not isinstance(data, dict):
            raise ScenarioError(f"{path or 'scenario'}: must be a mapping of keys to values; "
                                f"got {type(data).__name__}")
        self.data, self.path, self.used = data, path, set()

    def _name(self, key):
        return f"{self.path}.{key}" if self.path else key

    def number(self, key, default=_REQUIRED, check=None, allowed="a number"):
        self.used.add(key)
        if key not in self.data or self.data[key] is None and default is not _REQUIRED:
            if default is _REQUIRED:
                raise ScenarioError(f"{self._name(key)}: missing; expected {allowed}")
            return default
        v = self.data[key]
        if not _is_number(v):
            raise ScenarioError(f"{self._name(key)}: expected {allowed}; got {v!r}")
        if check is not None and not check(v):
            raise ScenarioError(f"{self._name(key)}: {v!r} is out of range; allowed: {allowed}")
        return float(v)

    def optional_number(self, key, check, allowed):
        """A number, or null/absent (None)."""
        self.used.add(key)
        if self.data.get(key) is None:
            return None
        return self.number(key, check=check, allowed=allowed)

    def choice(self, key, choices, default=_REQUIRED):
        self.used.add(key)
        allowed = " | ".join(choices)
        if key not in self.data:
            if default is _REQUIRED:
                raise ScenarioError(f"{self._name(key)}: missing; expected one of {allowed}")
            return default
        v = self.data[key]
        if not isinstance(v, str) or v not in choices:
            raise ScenarioError(f"{self._name(key)}: expected one of {allowed}; got {v!r}")
        return v

    def flag(self, key, default):
        self.used.add(key)
        v = self.data.get(key, default)
        if not isinstance(v, bool):
            raise ScenarioError(f"{self._name(key)}: expected true or false; got {v!r}")
        return v

    def text(self, key):
        self.used.add(key)
        v = self.data.get(key)
        if not isinstance(v, str) or not v.strip() or any(c in v for c in "/\\"):
            raise ScenarioError(f"{self._name(key)}: expected a non-empty name without slashes; "
                                f"got {v!r}")
        return v.strip()

    def section(self, key, required=True):
        self.used.add(key)
        if key not in self.data or self.data[key] is None:
            if required:
                raise ScenarioError(f"{self._name(key)}: missing section")
            return None
        return _Section(self.data[key], self._name(key))

    def done(self):
        unknown = sorted(set(self.data) - self.used, key=str)
        if unknown:
            raise ScenarioError(f"{self._name(unknown[0])}: unknown key; allowed here: "
                                f"{', '.join(sorted(self.used))}")


@dataclass(frozen=True)
class Outputs:
    csv: bool = True
    npz: bool = True
    figures: bool = True


@dataclass(frozen=True)
class Scenario:
    name: str
    crane: params.Crane
    motion: params.ShipMotion
    feedback: params.DelayedFeedback | None
    boom: BoomDrive
    platform: bool
    sensors: params.Sensors | None
    horizon: float
    theta0: float
    outputs: Outputs
    source: str = ""

    def uncontrolled(self) -> "Scenario":
        """The same scenario without the controller (the reference for the reduction)."""
        from dataclasses import replace

        boom = BoomDrive.PID if self.platform else BoomDrive.FIXED
        return replace(self, feedback=None, boom=boom)


def _positive(v):
    return v > 0


def _crane(sec: _Section) -> params.Crane:
    preset = sec.choice("preset", ("tacs1", "scale_model"))
    base = params.tacs1() if preset == "tacs1" else params.scale_model()
    luff = sec.number("luff_angle_deg", math.degrees(base.boom.luff_angle),
                      lambda v: 0 < v < 90, "a luff angle in (0, 90) deg")
    pole = sec.number("pid_pole_over_omega0", params.BOOM_POLE_OVER_OMEGA0, _positive,
                      "a number > 0 (the boom PID's pole over w0)")
    boom_mass = sec.number("boom_mass_kg", base.boom.mass, _positive, "a mass > 0 kg")
    length = sec.number("cable_length_m", base.cargo.cable_length, _positive,
                        "a cable length > 0 m")
    damping = sec.number("damping_per_s", base.cargo.damping, lambda v: v >= 0,
                         "a damping mu >= 0 1/s")
    mass = sec.number("cargo_mass_kg", base.cargo.mass, _positive, "a mass > 0 kg")
    sec.done()
    b = base.boom
    boom = params.Boom(b.pivot_distance, b.pivot_angle, b.length, deg(luff), boom_mass)
    cargo = params.Cargo(length, damping, mass, base.cargo.gravity)
    return params.design_crane(boom, cargo, pole)


def _harmonic(sec: _Section | None, unit: str) -> params.Harmonic:
    if sec is None:
        return params.Harmonic()
    if unit == "deg":
        amp = deg(sec.number("amplitude_deg", check=lambda v: abs(v) < 45,
                             allowed="an amplitude below 45 deg"))
    else:
        amp = sec.number("amplitude_m", check=lambda v: abs(v) < 50,
                         allowed="an amplitude below 50 m")
    freq = sec.number("frequency_hz", check=lambda v: 0 <= v <= 10,
                      allowed="a frequency in [0, 10] Hz")
    phase = deg(sec.number("phase_deg", 0.0))
    sec.done()
    return params.Harmonic(amp, freq, phase)


def _sea(sec: _Section, crane: params.Crane, preset: str) -> params.ShipMotion:
    res = sec.section("resonant", required=False)
    if res is not None:
        detuning = res.number("detuning", 0.0, lambda v: -0.9 < v < 10,
                              "a detuning in (-0.9, 10), e.g. 0.15 for +15 %")
        res.done()
        sec.done()
        if preset == "tacs1":
            return params.tacs1_resonant_motion(crane, detuning)
        return params.scale_model_resonant_motion(detuning)
    motion = params.ShipMotion(roll=_harmonic(sec.section("roll", False), "deg"),
                               pitch=_harmonic(sec.section("pitch", False), "deg"),
                               heave=_harmonic(sec.section("heave", False), "m"),
                               sway=_harmonic(sec.section("sway", False), "m"))
    sec.done()
    return motion


def _controller(sec: _Section | None) -> params.DelayedFeedback | None:
    if sec is None:
        return None
    kind = sec.choice("type", ("none", "delayed_feedback"))
    if kind == "none":
        sec.done()
        return None
    gain = sec.number("gain", check=lambda v: abs(v) < 1, allowed="a gain k with |k| < 1")
    delay = sec.number("delay_s", check=_positive, allowed="a delay tau > 0 s")
    period = sec.number("sample_period_s", 0.01, _positive, "a sample period > 0 s")
    sec.done()
    try:
        return params.DelayedFeedback(gain, delay, period)
    except ValueError as exc:
        raise ScenarioError(f"{sec.path}: {exc}") from None


def _sensors(sec: _Section | None, period: float | None) -> params.Sensors:
    if sec is None:
        return params.Sensors(control_period=period or 0.005)
    rate = sec.optional_number("tilt_sample_rate_hz", _positive, "a rate > 0 Hz, or null")
    counts = sec.optional_number("encoder_counts_per_rev", lambda v: v >= 4,
                                 "a count >= 4 per revolution, or null")
    friction = sec.number("friction_Nm", 2.0, lambda v: v >= 0, "a friction torque >= 0 N m")
    sec.done()
    return params.Sensors(tilt_sample_rate=rate,
                          encoder_resolution=None if counts is None else 2 * math.pi / counts,
                          friction=friction, control_period=period or 0.005)


def parse_scenario(data, source: str = "") -> Scenario:
    """A ``Scenario`` from the parsed YAML (a dict); raises ``ScenarioError``."""
    top = _Section(data, "")
    name = top.text("name")
    crane_sec = top.section("crane")
    preset = crane_sec.data.get("preset")
    crane = _crane(crane_sec)
    motion = _sea(top.section("sea"), crane, preset)
    feedback = _controller(top.section("controller", required=False))
    platform = top.flag("platform", False)
    default_boom = "pid" if (feedback is not None or platform) else "fixed"
    boom = BoomDrive(top.choice("boom", ("fixed", "ideal", "pid"), default_boom))
    if feedback is not None and boom is BoomDrive.FIXED:
        raise ScenarioError("boom: fixed cannot follow a controller; choose ideal or pid")
    if feedback is None and boom is BoomDrive.IDEAL:
        raise ScenarioError("boom: ideal needs a controller to follow; choose fixed or pid")
    if platform and boom is not BoomDrive.PID:
        raise ScenarioError("boom: on the platform the boom is driven by its servo; use pid")
    sensors_sec = top.section("sensors", required=False)
    if sensors_sec is not None and not platform:
        raise ScenarioError("sensors: only used with platform: true (the scale experiment)")
    sensors = (_sensors(sensors_sec, feedback.sample_period if feedback else None)
               if platform else None)
    horizon = top.number("horizon_s", check=lambda v: 0 < v <= 3600,
                         allowed="a horizon in (0, 3600] s")
    theta0 = deg(top.number("initial_cable_angle_deg", 0.0, lambda v: abs(v) < 80,
                            "an angle below 80 deg"))
    out_sec = top.section("outputs", required=False)
    outputs = Outputs()
    if out_sec is not None:
        outputs = Outputs(out_sec.flag("csv", True), out_sec.flag("npz", True),
                          out_sec.flag("figures", True))
        out_sec.done()
    top.done()
    return Scenario(name=name, crane=crane, motion=motion, feedback=feedback, boom=boom,
                    platform=platform, sensors=sensors, horizon=horizon, theta0=theta0,
                    outputs=outputs, source=source)


def load_scenario(path) -> Scenario:
    """Read and validate a scenario file; raises ``ScenarioError`` with a one-line message."""
    import yaml

    path = Path(path)
    try:
        text = path.read_text()
    except OSError as exc:
        raise ScenarioError(f"{path}: cannot read the scenario file ({exc.strerror})") from None
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        raise ScenarioError(f"{path}: not valid YAML{where}: "
                            f"{getattr(exc, 'problem', exc)}") from None
    try:
        return parse_scenario(data, str(path))
    except ScenarioError as exc:
        raise ScenarioError(f"{path}: {exc}") from None
    except ValueError as exc:  # a parameter dataclass refused a combination
        raise ScenarioError(f"{path}: {exc}") from None
