# Seed 002 in the time domain: a wheelset at 160 km/h on classic and on V-shaped sleepers (10
# degrees), the same sleepers and fastenings (docs/theory-two-rail-time-domain.md, "The seed
# papers"; the frequency domain of the same tracks: studies/v-shaped-vs-classic.yaml). The rail
# deflection under both wheels over the window: contact_vs_speed.csv (extremes) and
# history_160.csv (every step).
title: Wheelset at 160 km/h on classic and V-shaped sleepers (seed 002)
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
  time_domain:
    speeds: {min: 160, unit: km/h}
    vehicle: {wheel_mass: 586, body_mass: 7414, primary_stiffness: 0.88e6,
              primary_damping: 4e3, hertz_constant: 9.3e10}
    rail_surface: {kind: smooth}
    track_length: 45
    f_max: 1500
    history: [160]
compare:
  - {name: classic}
  - {name: v-shaped, layout: {kind: v-shaped, spacing: 0.6, angle_deg: 10}}
