# expect: 2:7: rail: expected a mapping (got a list)
rail: [timoshenko, 2.1e11]
support:
  pad: {stiffness: 120e6, loss_factor: 0.25}
  sleeper: {mass: 140}
  ballast: {stiffness: 50e6, loss_factor: 1.0}
layout:
  kind: classic
  spacing: 0.6
analyses:
  bands: {f_min: 10, f_max: 3000, f_step: 5}
