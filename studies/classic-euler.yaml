title: Classic ballasted track, UIC60 on 0.6 m sleepers (Euler-Bernoulli rail)
rail:
  beam: euler-bernoulli     # no shear deformation, no rotary inertia: A, G, kappa unused
  E: 2.1e11                 # Pa
  I: 3.055e-5               # m^4
  mass: 60.0                # kg/m
  loss_factor: 0.02
support:
  pad:     {stiffness: 120e6, loss_factor: 0.25}
  sleeper: {mass: 140}
  ballast: {stiffness: 50e6, loss_factor: 1.0}
layout:
  kind: classic
  spacing: 0.6
analyses:
  bands: {f_min: 10, f_max: 3000, f_step: 5}
