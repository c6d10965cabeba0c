# Fig 6.6 on the calibrated sensors (experiment_model.CALIBRATED: the tilt sensor lags 0.3 s and
# reads 0.1 deg of noise, the friction sticks), the law on the cable-angle observer (a Kalman
# filter on the encoders and the tilt sensor, its wave filter at this roll: docs/controllers.md).
# Remove controller.observer to see the raw rebuild's swing: 30 s peak 0.020 rad with the
# observer, 0.048 rad without (noise seed 0; the servo here is the preset's, without the
# calibrated model's torque lag and pulling cable, whose lanes give 0.024 and 0.080 rad).
name: scale_fig6_6_observer
crane: {preset: scale_model}
sea:
  roll:  {amplitude_deg: 1.0, frequency_hz: 0.5}
  heave: {amplitude_m: 0.0127, frequency_hz: 1.0}
controller:
  type: delayed_feedback
  gain: 0.5
  delay_s: 0.55
  sample_period_s: 0.005
  observer: {}
platform: true
sensors: {tilt_sample_rate_hz: 20, encoder_counts_per_rev: 4000, friction_Nm: 2.0,
          breakaway_Nm: 2.6, tilt_lag_s: 0.3, tilt_noise_deg: 0.1}
horizon_s: 30
