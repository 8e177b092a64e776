title: Seed 003 (Fig. 8) - wheelset displacement and contact force with under-sleeper pads of bedding modulus 0, 0.15 and 0.3 N/mm^3, 120 km/h
# The track and wheel of 003-rail-pad-stiffness.yaml with pads of 200 kN/mm. An under-sleeper
# pad is a spring between the sleeper and the ballast, in series with the ballast's: over the
# same 0.364 m^2 of sleeper base per rail seat a bedding modulus of 0.15 N/mm^3 is 54.6 MN/m and
# 0.3 N/mm^3 is 109.2 MN/m, so the ballast spring of the one-rail model becomes
# 1 / (1 / 54.6 + 1 / k_usp): 54.6 (no pad), 27.3 and 36.4 MN/m. (The two-rail model of
# docs/theory-two-rail.md has under-sleeper pads of its own.)
rail:
  beam: timoshenko
  E: 2.1e11
  I: 3.038e-5
  mass: 60.21
  A: 7.67e-3
  G: 8.1e10
  kappa: 0.4
  loss_factor: 0
support:
  pad:     {stiffness: 200e6, loss_factor: 0}
  sleeper: {mass: 160}
  ballast: {stiffness: 54.6e6, loss_factor: 0}
layout: {kind: classic, spacing: 0.6}
analyses:
  time_domain:
    speeds: {min: 120, max: 120, unit: km/h}
    vehicle: {wheel_mass: 900, body_mass: 10313, primary_stiffness: 1.22e6, primary_damping: 30e3,
              hertz: {wheel_radius: 0.46, rail_profile_radius: 0.3, E: 2.1e11, poisson: 0.3}}
    track_length: 40
    history: [120]
sweep:
  support.ballast.stiffness: [54.6e6, 27.3e6, 36.4e6]
