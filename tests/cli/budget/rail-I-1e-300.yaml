# expect: rail.I
# issue 10 item 11: check said ok, run failed 'internal error: fastener without a node'
title: a rail of I 1e-300
rail: {beam: timoshenko, E: 2.1e11, I: 1e-300, mass: 60.0, A: 7.69e-3, G: 8.1e10, kappa: 0.4, loss_factor: 0.02}
support:
  pad: {stiffness: 120e6, loss_factor: 0.25}
  sleeper: {mass: 140}
  ballast: {stiffness: 50e6, loss_factor: 1.0}
layout: {kind: classic, spacing: 0.6}
analyses:
  bands: {f_min: 10, f_max: 3000, f_step: 5}
