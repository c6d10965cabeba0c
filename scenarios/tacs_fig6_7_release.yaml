# Fig 6.7a: the controlled T-ACS crane, forced at its resonances, released from 0.3 rad.
name: tacs_fig6_7_release
crane: {preset: tacs1}
sea:
  resonant: {detuning: 0.0}
controller: {type: delayed_feedback, gain: 0.05, delay_s: 2.5}
boom: pid
horizon_s: 600
initial_cable_angle_deg: 17.19
