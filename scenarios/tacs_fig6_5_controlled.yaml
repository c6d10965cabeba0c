# Fig 6.5: the T-ACS crane under delayed feedback, k = 0.05, tau = 2.5 s, boom on its PID.
# Copy this file, change the cable length and the sea, and run `cranedrake simulate FILE`.
name: tacs_fig6_5_controlled
crane:
  preset: tacs1
  cable_length_m: 27.127        # 89 ft
sea:
  roll:  {amplitude_deg: 1.0, frequency_hz: 0.0957}
  heave: {amplitude_m: 0.3048, frequency_hz: 0.1915}
controller:
  type: delayed_feedback
  gain: 0.05
  delay_s: 2.5
  sample_period_s: 0.01
boom: pid
horizon_s: 600
