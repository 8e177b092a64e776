# expect: 10:28: optimise.variables.support.pad.stiffness: the study with support.pad.stiffness = -1e+08 (the lower bound) is not valid: support.pad.stiffness: 
rail: {beam: euler-bernoulli, E: 2.1e11, I: 3.055e-5, mass: 60}
support:
  pad: {stiffness: 120e6, loss_factor: 0.25}
  sleeper: {mass: 140}
  ballast: {stiffness: 50e6, loss_factor: 1.0}
layout: {kind: classic, spacing: 0.6}
optimise:
  variables:
    support.pad.stiffness: [-1e8, 2e8]
  objective: {maximise: track.pinned_pinned_hz}
