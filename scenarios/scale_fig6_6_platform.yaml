# Fig 6.6: the controlled scale model on the platform, k = 0.5, tau = 0.55 s, realistic sensors.
name: scale_fig6_6_platform
crane: {preset: scale_model}
sea:
  roll:  {amplitude_deg: 1.0, frequency_hz: 0.5}
  heave: {amplitude_m: 0.0127, frequency_hz: 1.0}
controller: {type: delayed_feedback, gain: 0.5, delay_s: 0.55, sample_period_s: 0.005}
platform: true
sensors: {tilt_sample_rate_hz: 20, encoder_counts_per_rev: 4000, friction_Nm: 2.0}
horizon_s: 30
