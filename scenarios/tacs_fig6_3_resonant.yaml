# Fig 6.3a: the uncontrolled T-ACS crane, roll 1 deg at f0 and heave 1 ft at 2 f0.
name: tacs_fig6_3_resonant
crane: {preset: tacs1}
sea:
  resonant: {detuning: 0.0}
controller: {type: none}
boom: fixed
horizon_s: 600
