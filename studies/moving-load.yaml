title: Moving oscillating load, UIC60 Timoshenko rail on a Winkler foundation
rail:
  beam: timoshenko
  E: 2.1e11
  I: 3.055e-5
  mass: 60.0
  A: 7.69e-3
  G: 8.1e10
  kappa: 0.4
  loss_factor: 0.02
foundation: {stiffness_per_m: 1.0e8, loss_factor: 0.2}
layout: {kind: continuous}
analyses:
  moving_load:
    speed:     {min: 0, max: 2000, points: 200, unit: m/s}     # up to about twice the critical speed
    frequency: {min: 0, max: 2000, points: 200}
    F0: 100e3
    F: 10e3
    dimensionless: true
