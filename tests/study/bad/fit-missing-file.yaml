# expect: 12:14: fit.measured[0].file: no-such-measurement.csv: No such file or directory (a regular CSV file of at most 64 MiB)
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
    - {file: no-such-measurement.csv}
