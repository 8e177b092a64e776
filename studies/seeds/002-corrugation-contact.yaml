title: Seed 002 (Bogacz et al. 2014, Fig. 7) - wheel-rail contact force against speed over a 0.010 mm, 50 mm corrugation, on the real track and on a nearly rigid rail
# Their "simplified theory of wheel-rail interaction": a round wheel on its Hertz spring over a
# sinusoidal corrugation (amplitude 0.010 mm, wavelength 50 mm) at 10-100 km/h. Case 1: the
# classic UIC60 track (pads 120 MN/m, sleepers 140 kg, ballast 50 MN/m, loss factors); case 2:
# the rail made nearly rigid (E x 1000 on rigid supports, f_max set: its 34 kHz pinned-pinned
# frequencies are of no interest), the seed's model. The wheel's resonance on the Hertz spring,
# sqrt(C_H-linearised / M_w) / 2 pi ~ 240 Hz, meets the corrugation frequency V / 50 mm at
# 40-45 km/h on the rigid rail (the seed: 40-60 km/h, bouncing at 50 km/h with about 3 times
# the static load; about 1.7 times at 100 km/h). The vehicle (586 kg wheel, 7414 kg body,
# 0.88 MN/m and 4 kN s/m) and C_H = 9.3e10 N/m^1.5 are not the seed's (it gives none): those of
# seed 001 and a UIC60 / 0.46 m wheel contact.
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
  time_domain:
    speeds: {min: 10, max: 100, step: 5, unit: km/h}
    vehicle: {wheel_mass: 586, body_mass: 7414, primary_stiffness: 0.88e6,
              primary_damping: 4e3, hertz_constant: 9.3e10}
    rail_surface: {kind: corrugation, amplitude: 1.0e-5, wavelength: 0.05}
    track_length: 120
sweep:
  zip: true
  rail:
    - {beam: timoshenko, E: 2.1e11, I: 3.055e-5, mass: 60.0, A: 7.69e-3, G: 8.1e10, kappa: 0.4,
       loss_factor: 0.02}
    - {beam: euler-bernoulli, E: 2.1e14, I: 3.055e-5, mass: 60.0, loss_factor: 0.02}
  support:
    - {pad: {stiffness: 120e6, loss_factor: 0.25}, sleeper: {mass: 140},
       ballast: {stiffness: 50e6, loss_factor: 1.0}}
    - rigid
  analyses.time_domain.track_length: [120, 30]
  analyses.time_domain.f_max: [0, 2000]
