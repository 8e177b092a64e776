# A wheelset's pair of loads moving on the periodic two-rail track: both rails on concrete beam
# sleepers, the in-phase pair (equal loads on both rails) and the out-of-phase pair (opposite
# loads), constant and oscillating, against speed (docs/theory-moving-periodic.md, section 13;
# the keys: docs/study-format.md, "Two rails"). tests/two_rail/test_tr_moving.c and
# tests/two_rail_td/test_ttd_moving.c check the solver against the one-rail model, the
# stationary two-rail receptance and the two-rail time domain.
title: Moving wheelset loads on two rails, beam sleepers, classic 0.6 m
rail:                          # UIC60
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
    ballast: {stiffness_per_m: 38.46e6, loss_factor: 1.0}   # 100 MN/m over 2.6 m
support:
  pad: {stiffness: 120e6, loss_factor: 0.25}
layout: {kind: classic, spacing: 0.6}
analyses:
  moving_load:
    speed:     {min: 50, max: 400, points: 8, unit: km/h}
    frequency: {min: 0, max: 600, points: 3}
    F0: 100e3
    F: 10e3
    periodic_oscillating: true
    pair: both
