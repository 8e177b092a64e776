# expect: 10:30: optimise.variables.support.pad.loss_factor: log needs bounds > 0 (got [0, 0.5])
rail: {beam: euler-bernoulli, E: 2.1e11, I: 3.055e-5, mass: 60}
support:
  pad: {stiffness: 120e6, loss_factor: 0.25}
  sleeper: {mass: 140}
  ballast: {stiffness: 50e6, loss_factor: 1.0}
layout: {kind: classic, spacing: 0.6}
optimise:
  variables:
    support.pad.loss_factor: {min: 0, max: 0.5, log: true}
  objective: {maximise: track.pinned_pinned_hz}
