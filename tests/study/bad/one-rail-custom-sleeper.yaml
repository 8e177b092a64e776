# expect: 19:16: layout.supports[1].sleeper: a key of the two-rail model (expected track: {rails: 2})
rail:
  beam: timoshenko
  E: 2.1e11
  I: 3.055e-5
  mass: 60.0
  A: 7.69e-3
  G: 8.1e10
  kappa: 0.4
support:
  pad: {stiffness: 120e6, loss_factor: 0.25}
  sleeper: {mass: 140}
  ballast: {stiffness: 50e6, loss_factor: 1.0}
layout:
  kind: custom
  period: 1.2
  supports:
    - {x: 0.0}
    - {x: 0.6, sleeper: weak}
analyses:
  bands: {f_min: 10, f_max: 2000, f_step: 5}
