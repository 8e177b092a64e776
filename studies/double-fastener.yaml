title: Wide sleepers with two fasteners per rail, 0.65 m spacing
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
  pad:     {stiffness: 200e6, loss_factor: 0.25}   # per fastener
  sleeper: {mass: 200, pitch_inertia: 4}           # kg, kg m^2 (share of one rail)
  ballast: {stiffness: 60e6, loss_factor: 1.0}     # pitch_stiffness defaults to stiffness gap^2/4
layout:
  kind: double-fastener
  spacing: 0.65             # m, sleeper centre to centre
  fastener_gap: 0.25        # m, between the two fasteners of one sleeper
analyses:
  bands: {f_min: 10, f_max: 3000, f_step: 5}
