# Seed 002: classic against V-shaped sleepers, the same sleepers and fastenings, two rails
# (docs/theory-two-rail.md, "The seed papers"; the two-rail keys: docs/study-format.md, "Two
# rails"). tests/two_rail/test_tr_seeds.c computes the same with the library called directly.
title: Classic against V-shaped sleepers (10 degrees), two rails (seed 002)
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
  gauge: 1.5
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
    loss_factor: 0.01
    ballast: {stiffness_per_m: 38.46e6, loss_factor: 1.0}
support:
  pad: {stiffness: 120e6, loss_factor: 0.25}
layout: {kind: classic, spacing: 0.6}
analyses:
  bands: {f_min: 10, f_max: 3000, f_step: 5}
  receptance:
    f_min: 1                   # from the quasi-static deflection under a wheelset ...
    f_max: 3000
    points: 400
    loads:                     # ... at positions along the layout's period (1.2 m)
      - {kind: in-phase, at: support}
      - {kind: in-phase, at: 0.15}
      - {kind: in-phase, at: 0.3}
      - {kind: in-phase, at: 0.45}
      - {kind: in-phase, at: 0.6}
      - {kind: in-phase, at: 0.9}
      - {kind: rail0, at: midspan}
    response_at: [1.2, 6.0]
    sleepers: [0, 1]
compare:
  - {name: classic}
  - {name: v-shaped, layout: {kind: v-shaped, spacing: 0.6, angle_deg: 10}}
