# The landing of tacs_landing_ss3.yaml with the thesis's swing law on the luff while the cargo
# is lowered and lifted (issue 28; docs/landing.md, "The swing law in the loop"): the delayed
# cable-angle feedback x_p = x_0 + k l sin(theta(t - tau)) (eq 5.4, in inertial coordinates:
# the ship's measured roll cancelled), l the paid-out length, on a luff drive limited to
# 0.05 rad/s. k = 0.3 with tau = 4 s: about the best delay of the delay equation (eq 5.6,
# `cranedrake stability`) over the lowering's rope lengths, 35-43 m (3.9-4.3 s; damping
# ratio 0.32). The summary compares the same landing with the boom held.
name: tacs_landing_ss3_swing_law
crane:
  preset: tacs1
  damping_per_s: 0.001           # params.REAL_SEA_CARGO_DAMPING
  luff_angle_deg: 50             # puts the boom tip over the barge's deck (30 deg reaches past it)
sea: {spectrum: jonswap, hs_m: 1.0, tp_s: 7.5, heading_deg: 90, seed: 0, components: 150}
ship: {rao: tacs1_bem}
slew_deg: 90                     # over the starboard side, where the lighter lies
horizon_s: 300
controller: {type: delayed_feedback, gain: 0.3, delay_s: 4.0, sample_period_s: 0.01}
landing:
  lighter: {rao: lighter_barge_bem, beam_m: 21.95, gap_m: 2.0, deck_height_m: 1.88}
  start_height_m: 8
  routine: {mode: routine}
  luff_drive: {rate_rad_s: 0.05, servo_gain_per_s: 2.0}
