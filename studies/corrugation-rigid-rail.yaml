title: Wheel over a 0.010 mm, 50 mm corrugation on a nearly rigid rail (seed 002, Fig. 7)
# The "simplified theory of wheel-rail interaction" of seed 002 (Bogacz et al. 2014): the wheel
# on its Hertz spring over a corrugated rail that hardly yields. Its resonance
# sqrt(k_H / M_w) / 2 pi ~ 240 Hz meets the corrugation frequency V / 50 mm at 40-45 km/h: the
# wheel bounces (contact lost, peak ~3.7 times the static load; the seed: ~3 times at 50 km/h)
# and the force fluctuation falls again above it (1.4 times at 100 km/h; the seed: 1.7). The
# rail is made nearly rigid by E x 1000 on rigid supports; f_max is set because its
# pinned-pinned frequencies (34 kHz) are of no interest here. On the real track
# (corrugation.yaml) the rail's receptance moves and damps this resonance away.
rail:
  beam: euler-bernoulli
  E: 2.1e14
  I: 3.055e-5
  mass: 60.0
  loss_factor: 0.02
support: rigid
layout: {kind: classic, spacing: 0.6}
analyses:
  time_domain:
    speeds: {min: 10, max: 100, step: 5, unit: km/h}
    vehicle: {wheel_mass: 586, body_mass: 7414, primary_stiffness: 0.88e6,
              primary_damping: 4e3, hertz_constant: 9.3e10}
    rail_surface: {kind: corrugation, amplitude: 1.0e-5, wavelength: 0.05}
    track_length: 30
    f_max: 2000
