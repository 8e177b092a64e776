# expect: 14:7: optimise.tied.support.sleeper.mass: support.pad.stiffness is not a variable (expected constant or layout.spacing)
rail: {beam: euler-bernoulli, E: 2.1e11, I: 3.055e-5, mass: 60}
support:
  pad: {stiffness: 120e6, loss_factor: 0.25}
  sleeper: {mass: 140}
  ballast: {stiffness: 50e6, loss_factor: 1.0}
layout: {kind: classic, spacing: 0.6}
optimise:
  variables:
    layout.spacing: [0.5, 0.7]
  tied:
    support.sleeper.mass:
      constant: 100
      support.pad.stiffness: 1e-6
  objective: {maximise: track.pinned_pinned_hz}
