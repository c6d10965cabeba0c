# Fig 6.4a: the uncontrolled scale model on the ship-motion platform, realistic sensors.
name: scale_fig6_4_platform
crane: {preset: scale_model}
sea:
  resonant: {detuning: 0.0}
controller: {type: none}
platform: true
sensors: {tilt_sample_rate_hz: 20, encoder_counts_per_rev: 4000, friction_Nm: 2.0}
horizon_s: 40
