# expect: 9:3: optimise.objective: missing required key ({minimise: FIGURE} or {maximise: FIGURE})
rail: {beam: euler-bernoulli, E: 2.1e11, I: 3.055e-5, mass: 60}
support:
  pad: {stiffness: 120e6, loss_factor: 0.25}
  sleeper: {mass: 140}
  ballast: {stiffness: 50e6, loss_factor: 1.0}
layout: {kind: classic, spacing: 0.6}
optimise:
  variables:
    layout.spacing: [0.5, 0.7]
