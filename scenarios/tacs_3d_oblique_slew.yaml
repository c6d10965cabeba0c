# The T-ACS crane in three dimensions (issue 12): the boom slewed 45 deg from the starboard
# beam toward the bow (slew_deg 45: from the bow toward starboard) over an oblique, resonant
# sea (roll and pitch 1 deg at the pendulum's frequency, a quarter period apart), both
# delayed-feedback laws on, and the operator slewing back over the starboard side (slew_deg
# 90) and hoisting to 45 ft.
name: tacs_3d_oblique_slew
crane:
  preset: tacs1
sea:
  roll:  {amplitude_deg: 1.0, frequency_hz: 0.0957, phase_deg: 0}
  pitch: {amplitude_deg: 1.0, frequency_hz: 0.0957, phase_deg: 90}
  heave: {amplitude_m: 0.3048, frequency_hz: 0.1914}
controller:
  type: delayed_feedback
  gain: 0.05
  delay_s: 2.5
  sample_period_s: 0.05
slew_deg: 45
crane3d:
  slew_controller: {gain: 0.05, delay_s: 2.5}
  operator:
    slew:  [{start_s: 60, duration_s: 30, slew_deg: 90}]
    hoist: [{start_s: 120, duration_s: 60, cable_length_m: 13.716}]
horizon_s: 240
