title: Ballast settlement (Hettler) under a wheel at 100 km/h, then the sweep over the settled track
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
  pad:     {stiffness: 22e6, damping: 60e3}        # seed 001 parameters
  sleeper: {mass: 140}
  ballast: {stiffness: 150e6, damping: 600e3}
layout: {kind: classic, spacing: 0.6}
defects:
  - {sleeper: 50, kind: fractured, stiffness_factor: 0.5}   # a weak sleeper near the middle
analyses:
  time_domain:
    speeds: {min: 60, max: 160, step: 20, unit: km/h}
    # the Hertz constant from the wheel (0.46 m, flat tread) and the UIC60 head (0.3 m), steel
    vehicle: {wheel_mass: 586, body_mass: 7414, primary_stiffness: 0.88e6,
              primary_damping: 4e3,
              hertz: {wheel_radius: 0.46, rail_profile_radius: 0.3, E: 2.1e11, poisson: 0.3}}
    track_length: 60
    settlement: {cycles: 1.0e6, speed: 100}
