# expect: 31:25: track.sleeper_types.cracked.crack.position: on the rail seat of rail 0 (expected a crack beside the seat)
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
  sleeper:
    model: beam
    length: 2.6
    mass: 320
    beam: timoshenko
    E: 33e9
    I: 1.4e-4
    A: 0.04904
    G: 13.75e9
    kappa: 0.8333
    ballast: {stiffness_per_m: 38.46e6, loss_factor: 1.0}
  sleeper_types:
    cracked:
      model: beam
      length: 2.6
      mass: 320
      beam: euler-bernoulli
      E: 33e9
      I: 1.4e-4
      crack: {position: -0.75}
      ballast: {stiffness_per_m: 5e7}
support:
  pad: {stiffness: 120e6, loss_factor: 0.25}
layout:
  kind: custom
  period: 1.2
  supports:
    - {x: 0.0}
    - {x: 0.6, sleeper: cracked}
analyses:
  bands: {f_min: 10, f_max: 2000, f_step: 5}
