# expect: rail
# two rails: was 'layout: internal error: a fastener without a node' (an overflowing node count)
title: two rails, rail I 1e-300
rail:                          # 60E1
  beam: timoshenko
  E: 2.1e11
  I: 1e-300
  mass: 60.21
  A: 7.67e-3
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
    ballast:                   # seed 003: 0.1 N/mm^3 under the centre, 0.2 under the ends,
      zones:                   # times a 0.3 m wide sleeper base (N/m^2 per metre of sleeper)
        - {from: -1.3, to: -0.5, stiffness_per_m: 6e7, loss_factor: 1.0}
        - {from: -0.5, to: 0.5, stiffness_per_m: 3e7, loss_factor: 1.0}
        - {from: 0.5, to: 1.3, stiffness_per_m: 6e7, loss_factor: 1.0}
support:
  pad: {stiffness: 200e6, loss_factor: 0.25}   # seed 003: 200 kN/mm
layout: {kind: classic, spacing: 0.6}
analyses:
  bands: {f_min: 10, f_max: 2000, f_step: 5}
  receptance:
    f_min: 1
    f_max: 2000
    points: 400
    loads:
      - {kind: in-phase, at: support}
      - {kind: rail0, at: midspan}
    response_at: [0.6, 3.0]
    sleepers: [0]
