title: Euler-Bernoulli rail on rigid point supports, 0.6 m apart
rail:
  beam: euler-bernoulli
  E: 2.1e11
  I: 3.055e-5
  mass: 60.0
support: rigid              # w = 0 at every support, rotation free: pure pinned-pinned spans
layout:
  kind: classic
  spacing: 0.6
analyses:
  bands: {f_min: 10, f_max: 5000, f_step: 5}
