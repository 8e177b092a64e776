title: Constant and oscillating moving load on the classic ballasted track, UIC60 on 0.6 m
rail:
  beam: timoshenko
  E: 2.1e11
  I: 3.055e-5
  mass: 60.0
  A: 7.69e-3
  G: 8.1e10
  kappa: 0.4
  loss_factor: 0.02
support:
  pad:     {stiffness: 120e6, loss_factor: 0.25}
  sleeper: {mass: 140}
  ballast: {stiffness: 50e6, loss_factor: 1.0}
layout: {kind: classic, spacing: 0.6}
analyses:
  moving_load:
    speed:     {min: 50, max: 400, points: 36, unit: km/h}
    frequency: {min: 0, max: 1500, points: 60}
    F0: 100e3
    F: 10e3
