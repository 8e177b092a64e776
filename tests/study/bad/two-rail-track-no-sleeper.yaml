# expect: 11:3: track.sleeper: missing required key (the sleeper of a two-rail track: {model, length, mass, ballast, ...})
rail:
  beam: timoshenko
  E: 2.1e11
  I: 3.055e-5
  mass: 60.0
  A: 7.69e-3
  G: 8.1e10
  kappa: 0.4
track:
  rails: 2
  gauge: 1.5
support:
  pad: {stiffness: 120e6, loss_factor: 0.25}
layout: {kind: classic, spacing: 0.6}
analyses:
  bands: {f_min: 10, f_max: 2000, f_step: 5}
