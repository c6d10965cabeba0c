# Fig 6.3b: the same, both frequencies detuned by +15 %.
name: tacs_fig6_3_detuned
crane: {preset: tacs1}
sea:
  resonant: {detuning: 0.15}
controller: {type: none}
boom: fixed
horizon_s: 600
