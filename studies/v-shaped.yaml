title: V-shaped (skewed) sleepers, 0.6 m mean spacing, 10 degrees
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
layout:
  kind: v-shaped
  spacing: 0.6              # m, mean sleeper spacing
  angle_deg: 10             # each sleeper skewed by +/- 10 degrees, alternately
  gauge: 1.5                # m; one rail sees 0.6 -/+ 1.5 tan(10 deg) = 0.3355 m and 0.8645 m
analyses:
  bands: {f_min: 10, f_max: 3000, f_step: 5}
