title: Calibration of the classic track from a hammer test above a sleeper
# The track of studies/classic.yaml with its support chain unknown: the pad and ballast
# stiffnesses and loss factors and the sleeper mass are fitted to the point receptance measured
# above a sleeper (studies/data/hammer-support.csv: 150 frequencies, 30 Hz - 2 kHz; a synthetic
# measurement with 1 % noise, studies/data/README.md says from which values). The study's own
# values below are where the fit starts.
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
  # at the fitted values: the receptance and the decay rate of the calibrated track
  receptance: {f_min: 30, f_max: 2000, points: 200, load_at: [support, midspan]}
fit:
  parameters:
    support.pad.stiffness:       {min: 30e6, max: 1e9, log: true}
    support.pad.loss_factor:     {min: 0.05, max: 1.0, log: true}
    support.ballast.stiffness:   {min: 10e6, max: 500e6, log: true}
    support.ballast.loss_factor: {min: 0.1, max: 3.0, log: true}
    support.sleeper.mass:        {min: 50, max: 400, log: true}
  measured:
    - {file: data/hammer-support.csv, load_at: support}
