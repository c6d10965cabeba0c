# The 3-D T-ACS controller as a real-time program (issue 29): the crane slewed 45 deg from the
# starboard beam toward the bow over the oblique resonant sea of tacs_3d_oblique_slew, both
# delayed-feedback laws (in the crane's plane and across it) on, the controller and the
# simulated crane over LCM on the 3-D crane's message set (CRANEDRAKE_CRANE3D_*). In one
# process over memq://:
#   cranedrake hil scenarios/tacs_3d_realtime_hil.yaml --silent 10:12
# (the crane's sensors silent from 10 to 12 s: both drives' safe hold). The operator's slew
# and luff stay where they start (the bus carries no operator moves under the law; the panel,
# CRANEDRAKE_CRANE3D_OPERATOR, takes the boom by hand).
name: tacs_3d_realtime_hil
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
  sample_period_s: 0.01
slew_deg: 45
crane3d:
  slew_controller: {gain: 0.05, delay_s: 2.5}
horizon_s: 30
realtime:
  lcm_url: memq://              # memq:// (this process) or your network's udpm:// URL
  sensor_period_s: 0.005        # the crane's sensor messages
  command_period_s: null        # null: the controller's sample period (10 ms)
  watchdog_periods: 4           # 20 ms of silence puts both drives on hold
  slew_rate_rad_s: null         # null: the 3-D crane's slew drive (crane3d's limits)
