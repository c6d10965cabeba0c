# The T-ACS controller as a real-time program (issue 29): Fig 6.5's crane, sea and law, the
# controller and the simulated crane over LCM. In one process over memq://:
#   cranedrake hil scenarios/tacs_realtime_hil.yaml --silent 10:12
# (the crane's sensors silent from 10 to 12 s: the watchdog's safe hold). On a network, give
# both halves your udpm:// URL and run `cranedrake controller` and `cranedrake plant-sim`
# (or your crane's PLC) on it.
name: tacs_realtime_hil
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
horizon_s: 30
realtime:
  lcm_url: memq://              # memq:// (this process) or your network's udpm:// URL
  sensor_period_s: 0.005        # the crane's sensor messages
  command_period_s: null        # null: the controller's sample period (10 ms)
  watchdog_periods: 4           # 20 ms of silence puts the boom on hold
  ramp_s: null                  # the bumpless blend between sources; null: the period
