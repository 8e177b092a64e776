title: Pad stiffness for the highest track decay rate over 500 Hz - 2 kHz
# The classic track with its pad stiffness free between 50 MN/m and 10 GN/m: which pad makes
# the EN 15461 decay rate, averaged over the one-third octave bands 500 Hz - 2 kHz, the highest?
# A stiffer pad couples the rail to the sleepers and raises the decay rate (0.6 dB/m at 50 MN/m,
# about 19 dB/m at 2 GN/m), but not without end: past a few GN/m the rail and the sleepers move
# together and the pads' damping no longer acts (docs/theory-optimise.md). Pads of this stiffness
# are beyond commercial ones: within their range the stiffest pad decays best.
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
layout: {kind: classic, spacing: 0.6}
analyses:
  receptance: {f_min: 50, f_max: 3000, points: 200, load_at: [support, midspan]}
optimise:
  variables:
    support.pad.stiffness: {min: 50e6, max: 1e10, log: true}
  objective:
    maximise: {decay_rate: {bands: [500, 2000]}}
  max_evaluations: 60
