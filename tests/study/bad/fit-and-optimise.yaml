# expect: 13:3: fit: give optimise or fit, not both
rail: {beam: euler-bernoulli, E: 2.1e11, I: 3.055e-5, mass: 60}
support:
  pad: {stiffness: 120e6, loss_factor: 0.25}
  sleeper: {mass: 140}
  ballast: {stiffness: 50e6, loss_factor: 1.0}
layout: {kind: classic, spacing: 0.6}
optimise:
  variables:
    layout.spacing: [0.5, 0.7]
  objective: {maximise: track.pinned_pinned_hz}
fit:
  parameters:
    support.pad.stiffness: [1e8, 2e8]
  measured:
    - {file: no.csv}
