# expect: 20:44: analyses.moving_load.frequency.points: 50 speeds x 41 frequencies > 0 = 2050 (speed, frequency) points, at most 2000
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
  kind: classic
  spacing: 0.6
analyses:
  moving_load:
    speed: {min: 10, max: 100, points: 50}
    frequency: {min: 0, max: 1000, points: 42}
    periodic_oscillating: true
