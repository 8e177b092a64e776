title: Classic, bi-periodic, V-shaped and double-fastener layouts side by side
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
  bands: {f_min: 10, f_max: 3000, f_step: 5}
compare:
  - {name: classic}
  - {name: bi-periodic, layout: {kind: bi-periodic, spacings: [0.5, 0.7]}}
  - {name: v-shaped, layout: {kind: v-shaped, spacing: 0.6, angle_deg: 10}}
  - name: double-fastener
    layout: {kind: double-fastener, spacing: 0.65, fastener_gap: 0.25}
    support.sleeper: {mass: 200, pitch_inertia: 4}
  - {name: soft-pads, support.pad.stiffness: 60e6}
