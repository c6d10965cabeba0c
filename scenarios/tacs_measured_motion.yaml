# A measured (here: synthesised) ship-motion record played back: the file gives the motion of the
# ship's centre line at the crane's station (see cranedrake/seas/measured.py for the format).
name: tacs_measured_motion
crane: {preset: tacs1, damping_per_s: 0.001}
sea: {motion_file: ss4_motion_record.csv}
controller: {type: delayed_feedback, gain: 0.05, delay_s: 2.5}
horizon_s: 120
