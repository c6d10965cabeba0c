# The release-0.2 default study, kept for comparison: the planar T-ACS crane 2 (Table 6.1, 89 ft
# hoist) over the starboard side of the T-ACS proxy ship (S175 RAOs, roll tuned to 9.4 s) in
# long-crested beam and bow-quartering seas, judged on the significant swing. The default is
# now tacs_operability.yaml (3-D, short-crested, every heading, the 3 h extreme).
#   cranedrake operability studies/tacs_planar_long_crested.yaml
name: tacs_planar_long_crested
ship:
  rao: tacs1_proxy
  speed_m_s: 0
crane:
  preset: tacs1
  damping_per_s: 0.001          # ASSUMPTION for a real sea (params.REAL_SEA_CARGO_DAMPING)
slew_deg: 90
grid:
  hs_step_m: 0.25
  hs_max_m: 4.0
  tp_s: {from_s: 5, to_s: 17, step_s: 1}
  headings_deg: [90, 135]       # beam (from port) and bow quartering
  spectrum: jonswap
  gamma: 3.3
  components: 200
duration_s: 600
seeds: 3
sample_period_s: 0.01
controllers:
  - {name: uncontrolled, type: none}
  - {name: thesis, type: delayed_feedback, gain: 0.05, delay_s: 2.5}
  - {name: k0.2, type: delayed_feedback, gain: 0.2, delay_s: 2.5}
  - {name: designed, type: designed}
criteria:
  significant_swing_deg: [2, 5]
  luff_rate_rad_s: 0.05         # the luff drive's rate limit (ASSUMPTION, params.crane3d)
  no_strike: true
sea_states: north_atlantic
