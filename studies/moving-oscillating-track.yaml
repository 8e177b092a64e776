title: Moving oscillating load on the periodic classic track, UIC60 on 0.6 m
# A wheel-rail force F e^{i 2 pi f t} moving at V: the displacement under the load over a
# sleeper passage at every (speed, f > 0), periodic_oscillating.csv (20-40 ms a point).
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
    speed:     {min: 50, max: 350, points: 13, unit: km/h}
    frequency: {min: 0, max: 1200, points: 5}
    periodic_oscillating: true
    F0: 100e3
    F: 10e3
