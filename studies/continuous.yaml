title: Euler-Bernoulli rail on a Winkler foundation
rail:
  beam: euler-bernoulli
  E: 2.1e11
  I: 3.055e-5
  mass: 60.0
  loss_factor: 0.02
foundation:                 # continuous support: no sleepers, no top-level support
  stiffness_per_m: 1e8      # N/m^2, per metre of rail
  loss_factor: 0.1
layout:
  kind: continuous
  period: 1.0               # m, the reference length mu is given for
analyses:
  bands: {f_min: 10, f_max: 3000, f_step: 5}
