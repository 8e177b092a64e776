title: Hanging, fractured and missing sleepers in a classic track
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
defects:
  - {sleeper: 0, kind: hanging, gap: 1.0e-3}
  - {sleeper: 3, kind: fractured, stiffness_factor: 0.3}
  - {sleeper: 7, kind: missing}
analyses:
  receptance:
    f_min: 10
    f_max: 3000
    points: 400
    # above the hanging sleeper, the fractured one, the gap of the missing one, and a regular
    # sleeper far away (metres from sleeper 0)
    load_at: [support, 1.8, 4.2, 9.0]
