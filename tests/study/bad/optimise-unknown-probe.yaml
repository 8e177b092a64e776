# expect: 11:26: optimise.objective.maximise: unknown figure decay_somewhere (expected a figure name or decay_at, receptance_at, decay_rate, stop_width_at)
rail: {beam: euler-bernoulli, E: 2.1e11, I: 3.055e-5, mass: 60}
support:
  pad: {stiffness: 120e6, loss_factor: 0.25}
  sleeper: {mass: 140}
  ballast: {stiffness: 50e6, loss_factor: 1.0}
layout: {kind: classic, spacing: 0.6}
optimise:
  variables:
    layout.spacing: [0.5, 0.7]
  objective: {maximise: {decay_somewhere: {f_hz: 100}}}
