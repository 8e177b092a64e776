# expect: analyses.bands.f_max
# a sweep of 10 cases of about 4e12 operations each (4e13 in all, the budget 7.2e12)
title: a long sweep
rail: {beam: timoshenko, E: 2.1e11, I: 3.055e-5, mass: 60.0, A: 7.69e-3, G: 8.1e10, kappa: 0.4, loss_factor: 0.02}
support:
  pad: {stiffness: 120e6, loss_factor: 0.25}
  sleeper: {mass: 140}
  ballast: {stiffness: 50e6, loss_factor: 1.0}
layout: {kind: classic, spacing: 0.6}
analyses:
  bands: {f_min: 10, f_max: 1e7, points: 1000000}
sweep:
  layout.spacing: [0.5, 0.52, 0.54, 0.56, 0.58, 0.6, 0.62, 0.64, 0.66, 0.68]
