"""Scenario files: a user's own ship motion, crane, cable, controller, sensors and horizon, in
YAML, loaded with Drake's ``yaml_load_typed`` onto the dataclass schema below and turned into
the parameter dataclasses of ``cranedrake.params``.

A mistake raises one ``ScenarioError`` that names the file, the field (as a dotted path) and
what is allowed. Units are in the key names (``_m``, ``_deg``, ``_hz``, ``_s``); inside,
everything is SI as elsewhere. Every key:

    name: my_case                      # required, used for output file names
    crane:
      preset: tacs1                    # tacs1 | scale_model (required)
      cable_length_m: 27.1             # optional overrides of the preset (null: the preset's)
      damping_per_s: 0.0
      cargo_mass_kg: 20321
      luff_angle_deg: 30
      boom_mass_kg: 12000
      pid_pole_over_omega0: 5
    sea:                               # one of: `resonant`, harmonics, a sea state, a record
      resonant: {detuning: 0.0}        # roll 1 deg at f0, heave (1 ft T-ACS, 0.5 in model) at 2 f0
      roll:  {amplitude_deg: 1.0, frequency_hz: 0.096, phase_deg: 0}
      pitch: {amplitude_deg: 0.0, frequency_hz: 0.0}
      heave: {amplitude_m: 0.3048, frequency_hz: 0.19}
      sway:  {amplitude_m: 0.0, frequency_hz: 0.0}
      # a sea state (cranedrake.seas.SeaState):
      spectrum: jonswap                # jonswap | pierson_moskowitz
      hs_m: 1.88                       # significant wave height
      tp_s: 8.8                        # peak period
      gamma: 3.3                       # JONSWAP peak enhancement
      heading_deg: 90                  # MSS: 0 following, 90 toward starboard (from port), 180 head
      spreading: null                  # cos-2s exponent s; null: long-crested
      seed: 0                          # the same seed gives the same sea
      components: 200
      # or a measured record (format in cranedrake/seas/measured.py), relative to this file:
      motion_file: record.csv
    ship:                              # with a sea state only
      rao: tacs1_proxy                 # tacs1_proxy | tacs1_bem | s175 | .csv | .nc | hull .yaml
      crane_position_m: [18.14, 8.28, -14.64]   # pedestal from the CG, ship axes
                                       #   (default: T-ACS crane 2)
      speed_m_s: 0
    controller:
      type: delayed_feedback           # none | delayed_feedback
      gain: 0.05                       # k, |k| < 1
      delay_s: 2.5                     # tau, a whole number of sample periods
      sample_period_s: 0.01
      cancellation: 1.0                # w: the measured motion the law cancels (0: the
                                       #   feedback in the ship's coordinates)
      cancel_translation: false        # true: the sway too, from sensors.mru (inertial law)
      observer: null                   # platform: true: the law on the cable-angle observer
                                       #   ({}: its wave filter at the scenario's roll;
                                       #   keys roll_frequency_hz, roll_rms_deg,
                                       #   roll_damping, cargo_accel_psd, boom_accel_psd)
    boom: pid                          # fixed | ideal | pid | computed_torque (eq 5.15;
                                       #   default: pid if controlled)
    platform: false                    # true: the scale model on the ship-motion platform
    sensors:                           # with platform: true; a key left out keeps the
      tilt_sample_rate_hz: 20          #   realistic default (params.Sensors), null is ideal
      encoder_counts_per_rev: 4000
      friction_Nm: 2.0                 # sliding (Coulomb) friction of the boom motor
      breakaway_Nm: null               # >= friction_Nm: stick-slip (Karnopp); null: smoothed
      tilt_lag_s: null                 # the tilt sensor's first-order filter; null: none
      tilt_noise_deg: null             # its Gaussian noise per reading; null: none
      noise_seed: 0
      mru: null                        # platform: false: the ship's motion reference unit
                                       #   the law reads ({}: params.Mru's defaults; keys
                                       #   output_rate_hz, bandwidth_hz, highpass_period_s,
                                       #   angle_noise_deg, translation_noise_m, ...); null:
                                       #   the motion exactly
    slew_deg: 90                       # the boom's slew from the bow toward starboard (as a
                                       #   study's and the seas' headings: 90 over the
                                       #   starboard side); a sea state is taken in its plane
    horizon_s: 600
    statistics_from_s: null            # the statistics' window is t >= this (a run from rest
                                       #   leaves out its start-up transient); null: 300 s
                                       #   (metrics.SEA_STATISTICS_FROM, at most half the
                                       #   horizon) in a sea state or a measured record, 0
                                       #   with the thesis's sinusoids
    initial_cable_angle_deg: 0
    crane3d:                           # optional: the crane in three dimensions (params.Crane3d)
      # the boom's starting slew is the scenario's slew_deg (from the bow toward starboard;
      # the old slew_angle_deg, from outboard toward the bow, still loads with a note)
      house_inertia_kg_m2: null        # null: the preset's (ASSUMPTION, params.crane3d)
      limits: {unlimited: false, luff_rate_rad_s: 0.05, luff_torque_Nm: null,
               slew_rate_rad_s: 0.10, slew_torque_Nm: null}    # null: the preset's
      slew_controller: {gain: 0.05, delay_s: 2.5}   # out-of-plane law, at the controller's period
      operator:                        # S-curve moves (cranedrake.builders.operator)
        slew:  [{start_s: 10, duration_s: 30, slew_deg: 0}]   # to over the bow
        luff:  [{start_s: 50, duration_s: 20, radius_m: 25}]
        hoist: [{start_s: 80, duration_s: 60, cable_length_m: 13.7}]
      initial_out_of_plane_angle_deg: 0
      wind:                            # optional: wind on the cargo (params.wind, seas.wind)
        mean_speed_m_s: 12             # U_0, the one-hour mean at 10 m (required)
        heading_deg: null              # blowing toward, counted as the sea's heading_deg;
                                       #   null: the sea's (a wind sea), else 270 (from
                                       #   starboard)
        height_m: 25                   # the cargo's height above the sea (ASSUMPTION)
        spectrum: froya                # froya (NPD gusts about the mean) | steady (mean only)
        components: 120                # the gusts' sinusoids over 1/2400-0.5 Hz
        seed: null                     # null: the sea's seed
        drag_coefficient: 1.05         # the container's faces' C_D (ASSUMPTION)
        drag_areas_m2: null            # [radial, tangential, vertical] C_D A; null: the
                                       #   20 ft container's, its length across the boom
    landing:                           # optional: land the cargo on a lighter alongside
                                       #   (cranedrake.builders.landing; a sea state only,
                                       #   the boom held at its luff angle, or luffed by
                                       #   the controller's law: the in-plane swing law)
      lighter: {rao: tacs1_proxy, beam_m: 21.95, gap_m: 2.0, deck_height_m: 1.88}
                                       # its RAO table (as ship.rao), beam, the gap between
                                       #   the hulls, its deck above its centre of gravity
      start_height_m: 8                # the cargo's bottom above the deck at the start
      container: {length_m: 6.096, width_m: 2.438, height_m: 2.438, mass_kg: null,
                  corner_stiffness_N_m: 1e8, corner_dissipation_s_m: 1.43, friction: 0.3}
      hoist: {ea_N: 5e7, damping_ratio: 0.02, winch_speed_m_s: 0.5,
              winch_acceleration_m_s2: 0.5, winch_gain_per_s: 5}
      routine: {mode: routine, hover_height_m: 2, descent_speed_m_s: 0.25, slack_m: 2,
                period_s: 0.1, predictor_period_s: 0.5, predictor_order: 20, window_s: 120,
                max_wait_s: 600, go_margin_m_s: 0.05, lookahead_s: 10, lift_off: true,
                dwell_s: 20, lift_speed_m_s: 0.5, measured_before: true}
                                       # mode: naive | routine | routine_ahc; lift_off: lift
                                       #   the cargo again after dwell_s on the deck;
                                       #   measured_before: r recorded window_s before t = 0
      luff_drive: {rate_rad_s: 0.05, servo_gain_per_s: 2}
                                       # the luff's drive under the controller's law (read
                                       #   with a controller section only)
      scale_delay_with_period: false   # the law's delay follows the rope's period: tau at
                                       #   the rope's length halfway down, tau sqrt(L / L_h)
      wind: null                       # optional: crane3d.wind's keys, on the container
                                       #   (its own drag areas unless drag_areas_m2)
    realtime:                          # optional: the controller as a real-time program
                                       #   (cranedrake controller | plant-sim | hil; the
                                       #   planar or the 3-D crane under its laws)
      lcm_url: memq://                 # memq:// (this process) or your network's udpm:// URL
      sensor_period_s: 0.005           # the crane's sensor messages
      command_period_s: null           # the commands; null: the controller's sample period
      watchdog_periods: 4              # sensor periods of silence before the safe hold
      ramp_s: null                     # the bumpless blend between reference sources;
                                       #   null: the pendulum's period
      luff_min_deg: 5                  # the reference's luff range
      luff_max_deg: 85
      luff_rate_rad_s: null            # the reference's rate limit; null: 0.05 rad/s
      luff_torque_Nm: null             # the torque's limit; null: 1.5 x the static moment
      slew_rate_rad_s: null            # 3-D crane: the slew's; null: crane3d's limits
      slew_torque_Nm: null
    outputs: {csv: true, csv_period_s: 0.1, npz: true, figures: true, animation: false}
                                       # the CSV every csv_period_s (the NPZ: every sample);
                                       #   animation: a Meshcat HTML

Where the values come from: the schema only reads the file. Its defaults are the parameter
dataclasses' own (``params.DelayedFeedback.sample_period``, ``params.Sensors``), a crane's
values not overridden are its preset's, and every range check is the parameter dataclasses'
(``params.ParameterError``), reported under the file's key. The YAML is read strictly
(``cranedrake.files.yaml_strict``): duplicate keys are errors, numbers are read as YAML 1.2 reads
them (``027`` is 27, ``1e3`` is 1000, ``1:00`` is not a number), and alias expansion is
bounded.

The module has no ``from __future__ import annotations``: ``yaml_load_typed`` reads the
schema's field types at run time.
"""

import dataclasses
import math
from dataclasses import dataclass, field, replace
from pathlib import Path

import yaml
from pydrake.common.yaml import yaml_load_typed

from cranedrake import advice, params, seas
from cranedrake.advice import warn
from cranedrake.builders import BoomDrive
from cranedrake.files.outputs import check_stem
from cranedrake.files.scenario_crane3d import DEFAULT_SLEW_DEG, _crane3d, old_slew_note
from cranedrake.files.scenario_motion import _motion, is_sea_state
from cranedrake.files.scenario_schema import (
    PRESETS,
    ControllerSpec,
    CraneSpec,
    Outputs,
    RealtimeSpec,
    ScenarioError,
    ScenarioFile,
    SensorsSpec,
    ShipSpec,
    _section,
    build_mru,
    check_schema,
)
from cranedrake.files.yaml_strict import StrictYamlError, load_yaml_file
from cranedrake.metrics import SEA_STATISTICS_FROM
from cranedrake.params import excerpt, require
from cranedrake.units import deg

# ---------------------------------------------------------------------------------------
# What a scenario is, once read
# ---------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Scenario:
    """One run: the crane, the sea, the controller, the boom drive, the horizon [s] and the
    released cable angle [rad]."""

    #: A run longer than an hour is an operability study's business, not one scenario's.
    MAX_HORIZON = 3600.0
    #: Released past 80 deg the cable would have gone slack on the way (the model's rigid
    #: cable needs tension).
    MAX_THETA0 = deg(80.0)

    name: str
    crane: params.Crane
    motion: object  # params.ShipMotion, seas.MotionComponents or seas.MeasuredMotion
    feedback: params.DelayedFeedback | None
    boom: BoomDrive
    platform: bool
    sensors: params.Sensors | None
    horizon: float
    theta0: float
    outputs: Outputs = field(default_factory=Outputs)
    source: str = ""
    #: The crane in three dimensions (a ``crane3d`` section), its laws, operator and phi_c(0).
    crane3d: params.Crane3d | None = None
    swing: params.SwingFeedback | None = None
    operator: object = None  # builders.crane3d.OperatorCommands
    phi0: float = 0.0
    #: The air's velocity at the 3-D crane's cargo (``crane3d.wind``; None: still air).
    wind: object = None  # seas.wind.WindComponents
    #: The statistics' window: t >= this [s] (``RunRecord.summary``).
    statistics_from: float = 0.0
    #: The ship's motion reference unit the laws read (``sensors.mru``; None: exact).
    mru: params.Mru | None = None
    #: The scale experiment's cable-angle observer (``controller.observer``; None: none).
    observer: params.CableObserver | None = None
    #: A sea state's sea (None for other motions).
    sea_state: seas.SeaState | None = None
    #: The warnings the scenario earned (``cranedrake.advice``), one line each.
    advice: tuple = ()
    #: A landing on a lighter (a ``landing`` section: ``files.scenario_landing``).
    landing: object = None
    #: The controller as a real-time program (a ``realtime`` section: ``RealtimeSettings``).
    realtime: object = None

    def __post_init__(self):
        require(
            math.isfinite(self.horizon) and 0 < self.horizon <= self.MAX_HORIZON,
            "horizon",
            f"in (0, {self.MAX_HORIZON:g}] s",
            self.horizon,
        )
        require(
            math.isfinite(self.statistics_from) and 0 <= self.statistics_from < self.horizon,
            "statistics_from",
            f"in [0, {self.horizon:g}) s (inside the horizon)",
            self.statistics_from,
        )
        require(
            math.isfinite(self.phi0) and abs(self.phi0) < self.MAX_THETA0,
            "initial out-of-plane angle",
            "below 80 deg (1.396 rad)",
            self.phi0,
            "phi0",
        )
        require(
            math.isfinite(self.theta0) and abs(self.theta0) < self.MAX_THETA0,
            "initial cable angle",
            "below 80 deg (1.396 rad)",
            self.theta0,
            "theta0",
        )

    def uncontrolled(self) -> "Scenario":
        """The same scenario without the controller (the reference for the reduction)."""
        boom = BoomDrive.PID if self.platform or self.crane3d else BoomDrive.FIXED
        return replace(self, feedback=None, boom=boom, swing=None, observer=None)


def _crane(spec: CraneSpec) -> params.Crane:
    base = PRESETS[spec.preset]()
    b, c = base.boom, base.cargo

    def value(key, preset_value):
        v = getattr(spec, key)
        return preset_value if v is None else v

    luff = value("luff_angle_deg", math.degrees(b.luff_angle))
    with _section("crane", spec, {"luff_angle": "luff_angle_deg", "mass": "boom_mass_kg"}):
        boom = params.Boom(
            b.pivot_distance, b.pivot_angle, b.length, deg(luff), value("boom_mass_kg", b.mass)
        )
    with _section(
        "crane",
        spec,
        {"cable_length": "cable_length_m", "damping": "damping_per_s", "mass": "cargo_mass_kg"},
    ):
        cargo = params.Cargo(
            value("cable_length_m", c.cable_length),
            value("damping_per_s", c.damping),
            value("cargo_mass_kg", c.mass),
            c.gravity,
        )
    with _section("crane", spec, {"pole": "pid_pole_over_omega0"}):
        return params.design_crane(
            boom, cargo, value("pid_pole_over_omega0", params.BOOM_POLE_OVER_OMEGA0)
        )


def _feedback(spec: ControllerSpec | None) -> params.DelayedFeedback | None:
    if spec is None:
        return None
    if spec.type == "none":  # a law's key on no law is a mistake, not a default
        given = [
            f.name
            for f in dataclasses.fields(ControllerSpec)
            if f.name != "type" and getattr(spec, f.name) != getattr(ControllerSpec(), f.name)
        ]
        if given:
            verb = "belongs" if len(given) == 1 else "belong"
            raise ScenarioError(
                f"controller: {', '.join(given)} {verb} to type delayed_feedback (this one is "
                "none): remove it or set type: delayed_feedback"
            )
        return None
    for key in ("gain", "delay_s"):
        if getattr(spec, key) is None:
            raise ScenarioError(
                f"controller.{key}: missing; a delayed_feedback controller needs gain and delay_s"
            )
    keys = {"gain": "gain", "delay": "delay_s", "sample_period": "sample_period_s"}
    keys.update(cancellation="cancellation", cancel_translation="cancel_translation")
    with _section("controller", spec, keys):
        return params.DelayedFeedback(
            spec.gain,
            spec.delay_s,
            spec.sample_period_s,
            spec.cancellation,
            spec.cancel_translation,
        )


def _observer(spec: ControllerSpec | None, motion, platform: bool) -> params.CableObserver | None:
    """``controller.observer``: the cable-angle observer, its wave filter at the scenario's own
    harmonic roll where the file leaves it out."""
    if spec is None or spec.observer is None:
        return None
    if spec.type != "delayed_feedback" or not platform:
        raise ScenarioError(
            "controller.observer: the cable-angle observer feeds the scale experiment's "
            "delayed-feedback law (platform: true, type: delayed_feedback)"
        )
    o = spec.observer
    roll = getattr(motion, "roll", None)
    harmonic = isinstance(roll, params.Harmonic) and roll.amplitude > 0 and roll.frequency_hz > 0
    if (o.roll_frequency_hz is None or o.roll_rms_deg is None) and not harmonic:
        raise ScenarioError(
            "controller.observer: give roll_frequency_hz and roll_rms_deg (the scenario's sea "
            "has no harmonic roll to take them from)"
        )
    frequency = roll.frequency_hz if o.roll_frequency_hz is None else o.roll_frequency_hz
    rms = roll.amplitude / math.sqrt(2.0) if o.roll_rms_deg is None else deg(o.roll_rms_deg)
    keys = {
        "roll_frequency": "roll_frequency_hz",
        "roll_rms": "roll_rms_deg",
        "roll_damping": "roll_damping",
        "cargo_accel_psd": "cargo_accel_psd",
        "boom_accel_psd": "boom_accel_psd",
    }
    with _section("controller.observer", o, keys):
        return params.CableObserver(
            roll_frequency=2.0 * math.pi * frequency,
            roll_rms=rms,
            roll_damping=o.roll_damping,
            cargo_accel_psd=o.cargo_accel_psd,
            boom_accel_psd=o.boom_accel_psd,
        )


def _sensors(spec: SensorsSpec | None, period: float) -> params.Sensors:
    spec = SensorsSpec() if spec is None else spec
    counts = spec.encoder_counts_per_rev
    if counts is not None and not counts > 0:
        raise ScenarioError(
            f"sensors.encoder_counts_per_rev = {excerpt(counts)}: must be >= 4 "
            "counts per revolution, or null for ideal encoders"
        )
    with _section(
        "sensors",
        spec,
        {
            "tilt_sample_rate": "tilt_sample_rate_hz",
            "encoder_resolution": "encoder_counts_per_rev",
            "friction": "friction_Nm",
            "tilt_lag": "tilt_lag_s",
            "tilt_noise": "tilt_noise_deg",
            "noise_seed": "noise_seed",
            "breakaway": "breakaway_Nm",
        },
    ):
        noise = None if spec.tilt_noise_deg is None else math.radians(spec.tilt_noise_deg)
        return params.Sensors(
            tilt_sample_rate=spec.tilt_sample_rate_hz,
            encoder_resolution=None if counts is None else 2 * math.pi / counts,
            friction=spec.friction_Nm,
            control_period=period,
            tilt_lag=spec.tilt_lag_s,
            tilt_noise=noise,
            noise_seed=spec.noise_seed,
            breakaway=spec.breakaway_Nm,
        )


def _name(text: str) -> str:
    try:
        return check_stem(text.strip())
    except ValueError as exc:
        raise ScenarioError(f"name: {exc}") from None


def build_scenario(spec: ScenarioFile, source: str = "") -> Scenario:
    """The ``Scenario`` a loaded ``ScenarioFile`` describes (range checks: the parameter
    dataclasses')."""
    name = _name(spec.name)
    crane = _crane(spec.crane)
    folder = Path(source).parent if source else Path(".")
    notes: list[str] = []  # an old key read in today's convention
    slew_deg = _slew(spec, notes)
    planar_slew = None if spec.crane3d is not None or spec.slew_deg is None else slew_deg
    motion, sea_and_table = _motion(
        spec.sea, crane, spec.crane.preset, spec.ship, folder, planar_slew
    )
    feedback = _feedback(spec.controller)
    observer = _observer(spec.controller, motion, spec.platform)
    default_boom = (
        "pid" if (feedback is not None or spec.platform or spec.crane3d is not None) else "fixed"
    )
    boom = BoomDrive(spec.boom or default_boom)
    if feedback is not None and boom is BoomDrive.FIXED:
        raise ScenarioError("boom: fixed cannot follow a controller; choose ideal or pid")
    if feedback is None and boom is BoomDrive.IDEAL:
        raise ScenarioError("boom: ideal needs a controller to follow; choose fixed or pid")
    if spec.platform and boom not in (BoomDrive.PID, BoomDrive.COMPUTED_TORQUE):
        raise ScenarioError(
            "boom: on the platform the boom is driven by its servo; use pid or computed_torque"
        )
    three_d = None
    if spec.crane3d is not None:
        if spec.platform:
            raise ScenarioError(
                "crane3d: the scale experiment's platform carries the planar "
                "crane only; remove platform or crane3d"
            )
        if boom is not BoomDrive.PID:
            raise ScenarioError(
                "boom: the 3-D crane's boom is always on its servos; use pid (or leave boom out)"
            )
        sea = None if sea_and_table is None else sea_and_table[0]
        three_d = _crane3d(spec.crane3d, crane, feedback, slew_deg, notes, sea)
    realtime = None
    if spec.realtime is not None:
        if spec.platform or spec.landing is not None:
            raise ScenarioError(
                "realtime: the message sets are the planar and the 3-D crane's on their ship "
                "(the scale experiment's and the landing's are not built); remove platform "
                "or landing"
            )
        if spec.sensors is not None and spec.sensors.mru is not None:
            raise ScenarioError(
                "sensors.mru: not with realtime (the simulated crane publishes the ship's exact "
                "motion; a motion reference unit over the bus is not built); remove one"
            )
        realtime = _realtime(spec.realtime, crane, feedback, three_d)
    landing = None
    if spec.landing is not None:
        landing = _landing(spec, crane, sea_and_table, slew_deg, folder, feedback)
    period = spec.outputs.csv_period_s
    if not (math.isfinite(period) and period > 0):
        raise ScenarioError(
            f"outputs.csv_period_s = {excerpt(period)}: must be > 0 s (the CSV's output "
            "period; the NPZ keeps every sample)"
        )
    if spec.outputs.animation and spec.platform:
        raise ScenarioError(
            "outputs.animation: only for the crane on its ship (platform: "
            "false); the scale experiment has no animation"
        )
    mru = None
    if spec.sensors is not None and not spec.platform:
        ship_only = dataclasses.replace(SensorsSpec(), mru=spec.sensors.mru)
        if spec.sensors != ship_only:
            raise ScenarioError(
                "sensors: on the ship only sensors.mru applies; the tilt sensor, the encoders "
                "and the friction are the scale experiment's (platform: true)"
            )
        mru = build_mru(spec.sensors.mru)
    elif spec.sensors is not None and spec.sensors.mru is not None:
        raise ScenarioError(
            "sensors.mru: the ship's motion reference unit is for a crane on its ship; the "
            "scale experiment measures the platform with its tilt sensor (platform: true)"
        )
    sensors = None
    if spec.platform:
        period = feedback.sample_period if feedback else params.Sensors.control_period
        sensors = _sensors(spec.sensors, period)
    if isinstance(motion, seas.MeasuredMotion) and spec.horizon_s > motion.duration:
        raise ScenarioError(
            f"horizon_s = {excerpt(spec.horizon_s)}: longer than the motion "
            f"file's record ({motion.duration:g} s)"
        )
    keys = {
        "horizon": "horizon_s",
        "theta0": "initial_cable_angle_deg",
        "phi0": "crane3d.initial_out_of_plane_angle_deg",
        "statistics_from": "statistics_from_s",
    }
    irregular = sea_and_table is not None or isinstance(motion, seas.MeasuredMotion)
    statistics_from = spec.statistics_from_s
    if statistics_from is None:  # the one default window (metrics.SEA_STATISTICS_FROM)
        statistics_from = min(SEA_STATISTICS_FROM, 0.5 * spec.horizon_s) if irregular else 0.0
    judged = crane if landing is None else _lowering_crane(crane, landing)
    earned = notes + _advice(judged, motion, sea_and_table, feedback, spec)
    warn(earned)
    with _section("", spec, keys):
        return Scenario(
            name=name,
            crane=crane,
            motion=motion,
            feedback=feedback,
            boom=boom,
            platform=spec.platform,
            sensors=sensors,
            horizon=spec.horizon_s,
            statistics_from=statistics_from,
            theta0=deg(spec.initial_cable_angle_deg),
            outputs=spec.outputs,
            source=source,
            mru=mru,
            observer=observer,
            sea_state=None if sea_and_table is None else sea_and_table[0],
            advice=tuple(earned),
            landing=landing,
            realtime=realtime,
            **(
                {}
                if three_d is None
                else dict(
                    crane3d=three_d[0],
                    swing=three_d[1],
                    operator=three_d[2],
                    phi0=three_d[3],
                    wind=three_d[4],
                )
            ),
        )


@dataclass(frozen=True)
class RealtimeSettings:
    """A scenario's ``realtime`` section, read: the LCM URL, the sensors' and the commands'
    periods [s] and the safety layer (``realtime.supervisor.Safety``)."""

    lcm_url: str
    sensor_period: float
    command_period: float
    safety: object


def _realtime(spec: RealtimeSpec, crane, feedback, three_d=None) -> RealtimeSettings:
    """The ``realtime`` section (``RealtimeSettings``): the planar crane under a controller,
    or with ``three_d`` (``_crane3d``'s) the 3-D crane under its laws
    (``realtime.crane3d_loop``: no slew or luff moves of the operator)."""
    from cranedrake.realtime.crane3d_loop import crane3d_safety
    from cranedrake.realtime.crane_loop import check_lcm_url
    from cranedrake.realtime.supervisor import crane_safety

    if feedback is None:
        raise ScenarioError(
            "realtime: the real-time controller runs a law; give a controller section "
            "(type: delayed_feedback)"
        )
    if three_d is not None:
        operator = three_d[2]
        for key, given in (("crane3d.operator.slew", operator.slew),
                           ("crane3d.operator.luff", operator.luff)):  # fmt: skip
            if given:
                raise ScenarioError(
                    f"{key}: not with realtime (over the bus the law's slew and luff commands "
                    "are the start angles; the operator takes the boom on the panel, "
                    "CRANEDRAKE_CRANE3D_OPERATOR); remove the moves or the realtime section"
                )
    elif spec.slew_rate_rad_s is not None or spec.slew_torque_Nm is not None:
        raise ScenarioError(
            "realtime.slew_rate_rad_s, realtime.slew_torque_Nm: the slew drive's limits are "
            "the 3-D crane's (a crane3d section); remove them"
        )
    keys = {"lcm_url": "lcm_url"}
    with _section("realtime", spec, keys):
        check_lcm_url(spec.lcm_url)
    for key in ("sensor_period_s", "command_period_s"):
        v = getattr(spec, key)
        if v is not None and not (math.isfinite(v) and 1e-4 <= v <= 1.0):
            raise ScenarioError(f"realtime.{key} = {excerpt(v)}: must be in [0.0001, 1] s")
    changes = dict(
        sensor_period=spec.sensor_period_s,
        watchdog_periods=spec.watchdog_periods,
        luff_min=math.radians(spec.luff_min_deg),
        luff_max=math.radians(spec.luff_max_deg),
    )
    if spec.ramp_s is not None:
        changes["ramp_s"] = spec.ramp_s
    if spec.luff_rate_rad_s is not None:
        changes["luff_rate"] = spec.luff_rate_rad_s
    if spec.luff_torque_Nm is not None:
        changes["luff_torque"] = spec.luff_torque_Nm
    for key in ("slew_rate", "slew_torque"):
        v = getattr(spec, "slew_rate_rad_s" if key == "slew_rate" else "slew_torque_Nm")
        if v is not None:
            changes[key] = v
    keys = {
        "watchdog_periods": "watchdog_periods",
        "sensor_period": "sensor_period_s",
        "ramp_s": "ramp_s",
        "luff_min": "luff_min_deg",
        "luff_rate": "luff_rate_rad_s",
        "luff_torque": "luff_torque_Nm",
        "slew_rate": "slew_rate_rad_s",
        "slew_torque": "slew_torque_Nm",
    }
    with _section("realtime", spec, keys):
        if three_d is None:
            safety = crane_safety(crane, **changes)
        else:
            safety = crane3d_safety(three_d[0], **changes)
    periods = [feedback.sample_period]
    if three_d is not None and three_d[1].slew is not None:
        periods.append(three_d[1].slew.sample_period)
    command = min(periods) if spec.command_period_s is None else spec.command_period_s
    return RealtimeSettings(spec.lcm_url, spec.sensor_period_s, command, safety)


def _landing(spec: ScenarioFile, crane, sea_and_table, slew_deg, folder, feedback):
    """The ``landing`` section (``files.scenario_landing``): a sea state only, the boom held
    at its luff angle or, with a ``controller``, luffed by its law (the in-plane swing law)."""
    from cranedrake.files.scenario_landing import build_landing
    from cranedrake.files.scenario_motion import ship_table

    if sea_and_table is None:
        raise ScenarioError(
            "landing: needs a sea state (sea: {hs_m, tp_s, ...}); the two ships' motions "
            "come from the same wave components"
        )
    for key, given in (
        ("crane3d", spec.crane3d is not None),
        ("platform", spec.platform),
        ("boom", spec.boom not in (None, "fixed")),
    ):
        if given:
            raise ScenarioError(
                f"{key}: not with a landing (the reduced landing model is the crane's plane: "
                "its boom held at its luff angle, or luffed by the controller's law); "
                f"remove {key}"
            )
    ship = spec.ship if spec.ship is not None else ShipSpec()
    _, position = ship_table(ship, spec.crane.preset, folder)
    sea, table = sea_and_table
    return build_landing(spec.landing, crane, sea, table, position[0], slew_deg, folder, feedback)


def _slew(spec: ScenarioFile, notes: list) -> float:
    """The boom's slew [deg] in the files' one convention (``scenario_crane3d.DEFAULT_SLEW_DEG``:
    from the bow toward starboard): ``slew_deg``, or the old ``crane3d.slew_angle_deg`` (from
    outboard, + toward the bow) read with a note."""
    old = spec.crane3d.slew_angle_deg if spec.crane3d is not None else None
    if old is not None:
        if spec.slew_deg is not None:
            raise ScenarioError(
                "slew_deg and crane3d.slew_angle_deg: give slew_deg (from the bow toward "
                "starboard) only; crane3d.slew_angle_deg is the old key (from outboard)"
            )
        notes.append(old_slew_note("crane3d.slew_angle_deg", old))
        return 90.0 - old
    if spec.slew_deg is None:
        return DEFAULT_SLEW_DEG
    if not math.isfinite(spec.slew_deg):
        raise ScenarioError(f"slew_deg: must be finite [deg]; got {excerpt(spec.slew_deg)}")
    if spec.crane3d is None and (spec.sea is None or not is_sea_state(spec.sea)):
        raise ScenarioError(
            "slew_deg: the planar crane's slew turns a sea state into its plane; the thesis's "
            "sinusoids and a measured record are already the motion in the crane's plane "
            "(remove slew_deg, or use a sea state or a crane3d section)"
        )
    return spec.slew_deg


def _lowering_crane(crane, landing):
    """The crane with its cable at a landing's rope length halfway down (from the start to the
    deck): the length at which the advice judges the controller's delay (the landing's rope
    is not the preset's cable)."""
    from cranedrake.builders.landing import halfway_length

    length = halfway_length(landing.scene, landing.container)
    return replace(crane, cargo=replace(crane.cargo, cable_length=length))


def _advice(crane, motion, sea_and_table, feedback, spec) -> list[str]:
    """The warnings a scenario earns (``cranedrake.advice``): zero cargo damping in an
    irregular sea, a delay off the stability chart's good region, a sea the RAO table does
    not resolve or beyond the steepness bound."""
    irregular = sea_and_table is not None or isinstance(motion, seas.MeasuredMotion)
    out = advice.cargo_damping(crane.cargo.damping, irregular, "crane.damping_per_s")
    if feedback is not None:
        out += advice.delayed_feedback(
            crane, feedback.gain, feedback.delay, "controller", feedback.sample_period
        )
    if sea_and_table is not None:
        sea, table = sea_and_table
        out += advice.rao_resolution(table, sea.spectrum, sea.gamma, [sea.tp], "sea.tp_s")
        out += advice.steepness(sea.hs, sea.tp, "sea")
    return out


def parse_scenario(data, source: str = "") -> Scenario:
    """A ``Scenario`` from parsed YAML (a dict); raises ``ScenarioError``.

    ``check_schema`` names the field of any structural mistake; Drake's ``yaml_load_typed``
    then reads the data onto ``ScenarioFile`` (from the data re-dumped as YAML, so that it
    reads the values as the strict parser did); ``build_scenario`` checks the ranges."""
    check_schema(data, ScenarioFile)
    try:
        spec = yaml_load_typed(schema=ScenarioFile, data=yaml.safe_dump(data))
    except (RuntimeError, ValueError, TypeError) as exc:  # check_schema should have said why
        raise ScenarioError(f"scenario: {exc}") from None
    return build_scenario(spec, source)


def load_scenario(path) -> Scenario:
    """Read and validate a scenario file; raises ``ScenarioError`` with a one-line message
    that starts with the file's path."""
    try:
        data = load_yaml_file(path)
        return parse_scenario(data, str(path))
    except (ScenarioError, StrictYamlError) as exc:
        raise ScenarioError(f"{path}: {exc}") from None
    except ValueError as exc:  # a parameter dataclass refused a combination
        raise ScenarioError(f"{path}: {exc}") from None
