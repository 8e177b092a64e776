# expect: analyses.time_domain.track_length
# issue 10 item 5: 4 GB and growing
title: a time-domain track of 1100 km
rail: {beam: timoshenko, E: 2.1e11, I: 3.055e-5, mass: 60.0, A: 7.69e-3, G: 8.1e10, kappa: 0.4, loss_factor: 0.02}
support:
  pad: {stiffness: 120e6, loss_factor: 0.25}
  sleeper: {mass: 140}
  ballast: {stiffness: 50e6, loss_factor: 1.0}
layout: {kind: classic, spacing: 0.6}
analyses:
  time_domain:
    speeds: {min: 100, max: 100, step: 10, unit: km/h}
    vehicle: {wheel_mass: 586, hertz_constant: 9.3e10}
    rail_surface: {kind: corrugation, amplitude: 1.0e-5, wavelength: 0.05}
    track_length: 1.1e6
