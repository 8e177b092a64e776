title: Classic ballasted track, UIC60 on 0.6 m sleepers
rail:
  beam: timoshenko          # euler-bernoulli | rayleigh | timoshenko
  E: 2.1e11                 # Pa
  I: 3.055e-5               # m^4
  mass: 60.0                # kg/m
  A: 7.69e-3                # m^2   (rayleigh, timoshenko)
  G: 8.1e10                 # Pa    (timoshenko)
  kappa: 0.4                #       (timoshenko)
  loss_factor: 0.02
support:                    # one support point; or the word: rigid
  pad:     {stiffness: 120e6, loss_factor: 0.25}   # damping: N s/m instead of loss_factor also allowed
  sleeper: {mass: 140}
  ballast: {stiffness: 50e6, loss_factor: 1.0}
layout:
  kind: classic             # classic | bi-periodic | v-shaped | double-fastener | custom | continuous
  spacing: 0.6              # bi-periodic: spacings: [0.5, 0.7]
analyses:
  bands: {f_min: 10, f_max: 3000, f_step: 5}
