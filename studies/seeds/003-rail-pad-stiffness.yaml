title: Seed 003 (Fig. 4) - wheelset displacement and contact force against the rail pad stiffness (60, 200, 600 kN/mm), 120 km/h
# The track of seed 003's finite element model: 60E1 rails on 0.6 m sleepers of 320 kg (160 kg
# per rail seat), a static wheel load of 110 kN (a 220 kN wheelset) at 120 km/h, primary
# suspension 1.22 MN/m and 30 kN s/m; rail pads of 60, 200 and 600 kN/mm, no damping in the pads
# and ballast (as in the paper). The ballast's bedding modulus (0.1 N/mm^3 under the centre,
# 0.2 under the ends of the sleeper) becomes one spring per rail seat: 0.15 N/mm^3 over half the
# base of a 2.6 m x 0.28 m sleeper (the width is not given), 54.6 MN/m. Not given either and
# chosen: the wheel's mass (900 kg of the 11.2 t per wheel) and the Hertz constant (a 0.46 m
# wheel on a 0.3 m rail head). Each case writes the history of its run (history_120.csv): the
# wheel's displacement w_wheel_m against its position, the quantity of the paper's Fig. 4.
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
  support.pad.stiffness: [60e6, 200e6, 600e6]
