# expect: 10:27: optimise.variables.support.pad.stifness: the study with support.pad.stifness = 1e+08 (the lower bound) is not valid: support.pad.stifness: unkn
rail: {beam: euler-bernoulli, E: 2.1e11, I: 3.055e-5, mass: 60}
support:
  pad: {stiffness: 120e6, loss_factor: 0.25}
  sleeper: {mass: 140}
  ballast: {stiffness: 50e6, loss_factor: 1.0}
layout: {kind: classic, spacing: 0.6}
optimise:
  variables:
    support.pad.stifness: [1e8, 2e8]
  objective: {maximise: track.pinned_pinned_hz}
