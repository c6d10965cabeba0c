# A lighter for the landing issue: a deck barge of 250 x 72 x 16 ft, the class of barge that
# lighters containers in Logistics Over the Shore (thesis ch 1), built as a box barge.
# Every value is an ASSUMPTION unless said otherwise.
name: lighter_barge
hull:
  type: box
  length_m: 76.2            # 250 ft
  beam_m: 21.95             # 72 ft
  draft_m: 3.0              # ASSUMPTION: loaded with a deck cargo of containers
  depth_m: 4.88             # 16 ft
  panels: 700
mass:
  kg_m: 4.0                 # ASSUMPTION: the hull's and the deck cargo's centre of gravity
  roll_gyradius_m: 7.7      # ASSUMPTION: 0.35 B
  pitch_gyradius_m: 19.0    # ASSUMPTION: 0.25 L
waves:
  frequencies_rad_s: {min: 0.15, max: 1.8, count: 30}
  headings_deg: [0, 30, 60, 90, 120, 150, 180, 210, 240, 270, 300, 330]
speed_m_s: 0.0              # moored alongside
# ASSUMPTION (when null): 0.05 of critical; a square-bilged barge has more (eddy making).
roll_damping_ratio: null
