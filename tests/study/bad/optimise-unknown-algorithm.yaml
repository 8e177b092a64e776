# expect: 12:14: optimise.algorithm: unknown NLopt algorithm GN_NONSENSE (e.g. GN_DIRECT_L, GN_ISRES, LN_BOBYQA, LN_COBYLA, LN_SBPLX, LN_NELDERMEAD)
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
  algorithm: GN_NONSENSE
