# expect: 13:14: fit.algorithm: a fit's algorithm is a local (LN_...) method (global: true adds a global pre-search)
rail: {beam: euler-bernoulli, E: 2.1e11, I: 3.055e-5, mass: 60}
support:
  pad: {stiffness: 120e6, loss_factor: 0.25}
  sleeper: {mass: 140}
  ballast: {stiffness: 50e6, loss_factor: 1.0}
layout: {kind: classic, spacing: 0.6}
fit:
  parameters:
    support.pad.stiffness: [1e8, 2e8]
  measured:
    - {file: ../../../studies/data/hammer-support.csv}
  algorithm: GN_DIRECT_L
