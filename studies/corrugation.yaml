title: Contact force against speed over a 0.010 mm, 50 mm corrugation, classic UIC60 track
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
    speeds: {min: 10, max: 200, step: 10, unit: km/h}
    vehicle: {wheel_mass: 586, body_mass: 7414, primary_stiffness: 0.88e6,
              primary_damping: 4e3, hertz_constant: 9.3e10}
    rail_surface: {kind: corrugation, amplitude: 1.0e-5, wavelength: 0.05}
    # no track_length: each speed's track is chosen from the track's decay (10-50 km/h: 17-22 m,
    # 140-200 km/h: 119 m; run.json lists them; docs/theory-time-domain.md)
    history: [100]
