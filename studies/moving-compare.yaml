title: Moving constant load on four layouts, 50 to 400 km/h (100 kN)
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
  moving_load:
    speed: {min: 50, max: 400, points: 36, unit: km/h}   # 160 km/h is on the grid
    F0: 100e3
compare:
  - {name: classic}
  - {name: bi-periodic, layout: {kind: bi-periodic, spacings: [0.5, 0.7]}}
  - {name: v-shaped, layout: {kind: v-shaped, spacing: 0.6, angle_deg: 5}}
  - name: double-fastener
    layout: {kind: double-fastener, spacing: 0.65, fastener_gap: 0.25}
    support.sleeper: {mass: 200, pitch_inertia: 4}
