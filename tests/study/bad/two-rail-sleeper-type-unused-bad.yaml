# expect: 25:7: track.sleeper_types.short: does not fit the track (track.gauge: 1.5 m does not fit the sleeper (rail seats at -/+0.75 m along it, beyond its ends at -/+0.7 m; expected gauge < length cos(angle) = 1.4))
rail:
  beam: timoshenko
  E: 2.1e11
  I: 3.055e-5
  mass: 60.0
  A: 7.69e-3
  G: 8.1e10
  kappa: 0.4
track:
  rails: 2
  sleeper:
    model: beam
    length: 2.6
    mass: 320
    beam: timoshenko
    E: 33e9
    I: 1.4e-4
    A: 0.04904
    G: 13.75e9
    kappa: 0.8333
    ballast: {stiffness_per_m: 38.46e6, loss_factor: 1.0}
  sleeper_types:
    short:
      model: rigid
      length: 1.4
      mass: 200
      ballast: {stiffness_per_m: 5e7}
support:
  pad: {stiffness: 120e6, loss_factor: 0.25}
layout: {kind: classic, spacing: 0.6}
analyses:
  bands: {f_min: 10, f_max: 2000, f_step: 5}
