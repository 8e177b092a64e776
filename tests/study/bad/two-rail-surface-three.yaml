# expect: 22:19: analyses.time_domain.rail_surface: a list of two rail surfaces, rail 0's and rail 1's (got 3 items)
rail:
  beam: timoshenko
  E: 2.1e11
  I: 3.055e-5
  mass: 60.0
  A: 7.69e-3
  G: 8.1e10
  kappa: 0.4
  loss_factor: 0.02
track:
  rails: 2
  sleeper: {model: rigid, length: 2.6, mass: 280, ballast: {stiffness_per_m: 38.46e6, loss_factor: 1.0}}
support:
  pad: {stiffness: 120e6, loss_factor: 0.25}
layout: {kind: classic, spacing: 0.6}
analyses:
  time_domain:
    speeds: {min: 100, unit: km/h}
    vehicle: {wheel_mass: 586, hertz_constant: 9.3e10}
    track_length: 30
    rail_surface: [{kind: smooth}, {kind: smooth}, {kind: smooth}]
