# Seed 000: a fractured sleeper and where along it the crack is (docs/theory-two-rail.md,
# "The seed papers"; the two-rail keys: docs/study-format.md, "Two rails"). tests/two_rail/
# test_tr_seeds.c computes the same with the library called directly.
title: Fractured sleeper, crack at the centre, at l/4 and at l/3 (seed 000)
rail:                          # both rails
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
  gauge: 1.5                   # m, between the rail seats
  sleeper:
    model: beam                # a concrete monoblock as a free-free Timoshenko beam
    length: 2.6                # m (seed 003, Table 1)
    mass: 320                  # kg (seed 003)
    beam: timoshenko
    E: 33e9                    # Pa (seed 003)
    I: 1.4e-4                  # m^4, a B70-type section between rail seat and centre
    A: 0.04904                 # m^2: 320 kg at 2510 kg/m^3 over 2.6 m (seed 003)
    G: 13.75e9                 # Pa, E / 2.4 (Poisson 0.2)
    kappa: 0.8333
    loss_factor: 0.01
    ballast: {stiffness_per_m: 38.46e6, loss_factor: 1.0}   # 100 MN/m over 2.6 m
support:
  pad: {stiffness: 120e6, loss_factor: 0.25}                 # per fastener
layout: {kind: classic, spacing: 0.6}
analyses:
  bands: {f_min: 10, f_max: 2000, f_step: 5}
  receptance:
    f_min: 10
    f_max: 2000
    points: 400
    loads:                     # above the sleeper that will crack (sleeper 0)
      - {kind: rail1, at: support}
      - {kind: in-phase, at: support}
    response_at: [0.3, 0.6, 1.8]
    sleepers: [0]              # seat and centre deflections and moments of sleeper 0
compare:
  - {name: intact}
  - name: crack-centre
    defects:                   # two beams: no moment, no shear across the crack
      - {sleeper: 0, kind: fractured,
         crack: {position: 0.0, rotational_stiffness: hinge, shear_stiffness: 0}}
  - name: crack-l4             # l/4 = 0.65 m from the centre, inside the rail seat at 0.75 m
    defects:
      - {sleeper: 0, kind: fractured,
         crack: {position: 0.65, rotational_stiffness: hinge, shear_stiffness: 0}}
  - name: crack-l3             # l/3 = 0.867 m from the centre, outside the rail seat
    defects:
      - {sleeper: 0, kind: fractured,
         crack: {position: 0.8667, rotational_stiffness: hinge, shear_stiffness: 0}}
