title: Receptance and decay rate, classic track, UIC60 on 0.6 m sleepers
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
layout:
  kind: classic
  spacing: 0.6
analyses:
  bands: {f_min: 10, f_max: 5000, f_step: 5}
  receptance:
    f_min: 10
    f_max: 5000
    points: 500
    spacing: log
    load_at: [support, midspan]
    response_at: [0.6, 1.8, 6.0]
