title: Bi-periodic sleeper spacing with the widest stopping band at the pinned-pinned frequency
# Two alternating spans with a mean spacing of 0.6 m (the second span is tied to the first:
# their sum stays 1.2 m): which split makes the stopping band at the pinned-pinned frequency of
# the longer span the widest? The band edges of 700 Hz - 1.6 kHz are all the figure needs.
rail:
  beam: timoshenko
  E: 2.1e11
  I: 3.055e-5
  mass: 60.0
  A: 7.69e-3
  G: 8.1e10
  kappa: 0.4
  loss_factor: 0.02
support:
  pad:     {stiffness: 120e6, loss_factor: 0.25}
  sleeper: {mass: 140}
  ballast: {stiffness: 50e6, loss_factor: 1.0}
layout: {kind: bi-periodic, spacings: [0.5, 0.7]}
analyses:
  bands: {f_min: 700, f_max: 1600, points: 2}
optimise:
  variables:
    layout.spacings[0]: [0.45, 0.6]
  tied:                          # block style: a [ in a flow mapping would start a list
    layout.spacings[1]:
      constant: 1.2
      layout.spacings[0]: -1
  objective:
    maximise: bands.pp_stop_width_hz
  max_evaluations: 80
