# Fig 6.7 with the scale model's gains: k = 0.5, tau = 0.55 s, released from 0.3 rad.
name: scale_fig6_7_release
crane: {preset: scale_model}
sea:
  roll:  {amplitude_deg: 1.0, frequency_hz: 0.5}
  heave: {amplitude_m: 0.0127, frequency_hz: 1.0}
controller: {type: delayed_feedback, gain: 0.5, delay_s: 0.55, sample_period_s: 0.005}
boom: pid
horizon_s: 60
initial_cable_angle_deg: 17.19
