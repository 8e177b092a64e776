# expect: 22:13: analyses.time_domain.run_in: must be > 0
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
  time_domain:
    speeds: {min: 10, max: 20, step: 10, unit: km/h}
    vehicle: {wheel_mass: 586, hertz_constant: 9.3e10}
    track_length: 60
    run_in: -0.1
