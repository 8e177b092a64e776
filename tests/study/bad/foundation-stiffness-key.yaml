# expect: 10:14: foundation.stiffness: unknown key (expected one of: stiffness_per_m, loss_factor, damping)
rail:
  beam: timoshenko
  E: 2.1e11
  I: 3.055e-5
  mass: 60.0
  A: 7.69e-3
  G: 8.1e10
  kappa: 0.4
foundation: {stiffness: 1e8}
layout:
  kind: continuous
analyses:
  bands: {f_min: 10, f_max: 3000, f_step: 5}
