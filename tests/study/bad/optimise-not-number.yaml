# expect: 10:5: optimise.variables.layout.kind: layout.kind is not a number in the study (it is "classic"): only numeric keys can be varied
rail: {beam: euler-bernoulli, E: 2.1e11, I: 3.055e-5, mass: 60}
support:
  pad: {stiffness: 120e6, loss_factor: 0.25}
  sleeper: {mass: 140}
  ballast: {stiffness: 50e6, loss_factor: 1.0}
layout: {kind: classic, spacing: 0.6}
optimise:
  variables:
    layout.kind: [0, 1]
  objective: {maximise: track.pinned_pinned_hz}
