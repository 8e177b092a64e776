# The two-rail time domain against the two-rail frequency domain, per family (crosscheck.h,
# ft_track_crosscheck_run): an in-phase pair of unit forces (the symmetric family) and an
# out-of-phase pair (the antisymmetric family) on the classic UIC60 track on rigid sleepers
# (the rigid body of the one-rail crosscheck's half-sleeper chain: 280 kg, 2.6 m, 2 x 50e6 N/m
# of ballast spread over its length). Static, (a) harmonic, (b) the constant pair moving at 100
# and 300 km/h against the periodic two-rail moving load (about 0.8 s of CPU per speed and
# family), (c) impulse through 10 cells, (d) the pinned-pinned peak. Rigid sleepers keep the
# run short (beam sleepers cost three times as much: --set track.sleeper.model=beam with the
# keys of studies/fractured-sleeper.yaml).
title: Two-rail time domain against frequency domain, per family, classic UIC60 track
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
    model: rigid
    length: 2.6
    mass: 280
    ballast: {stiffness_per_m: 38.46e6, loss_factor: 1.0}
support:
  pad: {stiffness: 120e6, loss_factor: 0.25}
layout: {kind: classic, spacing: 0.6}
analyses:
  crosscheck: {f_min: 20, f_max: 1500, points: 8, track_length: 120, n_cells: 10,
               speeds: [100, 300]}
