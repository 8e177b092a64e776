# expect: 24:9: track.sleeper.ballast.zones: 1 to 8 zones expected (got 9)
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
    ballast:
      zones:
        - {from: -1.3, to: -1.05, stiffness_per_m: 1e7}
        - {from: -1.05, to: -0.8, stiffness_per_m: 1e7}
        - {from: -0.8, to: -0.55, stiffness_per_m: 1e7}
        - {from: -0.55, to: -0.3, stiffness_per_m: 1e7}
        - {from: -0.3, to: -0.05, stiffness_per_m: 1e7}
        - {from: -0.05, to: 0.2, stiffness_per_m: 1e7}
        - {from: 0.2, to: 0.45, stiffness_per_m: 1e7}
        - {from: 0.45, to: 0.7, stiffness_per_m: 1e7}
        - {from: 0.7, to: 0.95, stiffness_per_m: 1e7}
support:
  pad: {stiffness: 120e6, loss_factor: 0.25}
layout: {kind: classic, spacing: 0.6}
analyses:
  bands: {f_min: 10, f_max: 2000, f_step: 5}
