# expect: 28:24: analyses.crosscheck.speeds: the moving constant load (b) needs a track that is its own mirror image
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
support:
  pad: {stiffness: 120e6, loss_factor: 0.25}
layout: {kind: v-shaped, spacing: 0.6, angle_deg: 5}
analyses:
  crosscheck: {speeds: [100]}
