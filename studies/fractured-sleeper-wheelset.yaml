# Seed 000 in the time domain: a wheelset on the whole track over a fractured sleeper, the crack
# at the centre, at l/4 and at l/3 (docs/theory-two-rail-time-domain.md, "The seed papers").
# The track of studies/fractured-sleeper.yaml; the cracked sleeper is sleeper 37 of the 45 m
# finite track, at the centre of the result window (the sleeper observed: its heave, roll,
# moments, ballast force and the bending at the crack against speed in sleeper_vs_speed.csv).
title: Wheelset over a fractured sleeper, crack at the centre, at l/4 and at l/3 (seed 000)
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
  gauge: 1.5
  sleeper:
    model: beam                # a concrete monoblock as a free-free Timoshenko beam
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
  time_domain:
    speeds: {min: 160, unit: km/h}
    vehicle: {wheel_mass: 586, body_mass: 7414, primary_stiffness: 0.88e6,
              primary_damping: 4e3, hertz_constant: 9.3e10}
    rail_surface: {kind: smooth}
    track_length: 45
    f_max: 1500
compare:
  - {name: intact}
  - name: crack-centre
    defects:                   # two beams: no moment, no shear across the crack
      - {sleeper: 37, kind: fractured,
         crack: {position: 0.0, rotational_stiffness: hinge, shear_stiffness: 0}}
  - name: crack-l4             # l/4 = 0.65 m from the centre, inside the rail seat at 0.75 m
    defects:
      - {sleeper: 37, kind: fractured,
         crack: {position: 0.65, rotational_stiffness: hinge, shear_stiffness: 0}}
  - name: crack-l3             # l/3 = 0.867 m from the centre, outside the rail seat
    defects:
      - {sleeper: 37, kind: fractured,
         crack: {position: 0.8667, rotational_stiffness: hinge, shear_stiffness: 0}}
