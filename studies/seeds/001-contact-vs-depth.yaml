title: Seed 001 (Yang et al. 2021, Fig. 6) - wheel-rail contact force against the depth of a unimodal or bimodal rail dip, above a sleeper and at mid-span, 250 km/h
# The high-speed track of Yang et al. (2021): CN60 rail on 0.6 m sleepers, pads 22 MN/m and
# 60 kN s/m, ballast 150 MN/m and 600 kN s/m (their section 2.2), one wheel (586 kg) carrying
# 7414 kg through a primary suspension of 0.88 MN/m and 4 kN s/m, at 250 km/h, over a 1 m long
# dip of depth 0.1, 0.3 or 0.5 mm (their eqs 1-2; the bimodal dip with its defaults: middle hump
# at a1 / 3, flanks L / 4). Sleeper S3 of the paper is the sleeper at x = 31.8 m (index 53):
# the dip is centred on it (start 31.3 m) or on the middle of the span S3-S4 (start 31.6 m); both
# lie in the result window (three bays from 31.2 m). Not given by the paper, chosen here: the
# sleeper mass (170 kg per rail seat, half a 340 kg concrete sleeper) and the rail head's
# transverse radius (0.3 m; the wheel's rolling radius is 0.43 m). A 2D beam on discrete springs
# stands for their 3D solid model (docs/validation.md).
rail:
  beam: timoshenko
  E: 2.1e11
  I: 3.217e-5
  mass: 60.64
  A: 7.745e-3
  G: 8.1e10
  kappa: 0.4
  loss_factor: 0
support:
  pad:     {stiffness: 22e6, damping: 60e3}
  sleeper: {mass: 170}
  ballast: {stiffness: 150e6, damping: 600e3}
layout: {kind: classic, spacing: 0.6}
analyses:
  time_domain:
    speeds: {min: 250, max: 250, unit: km/h}
    vehicle: {wheel_mass: 586, body_mass: 7414, primary_stiffness: 0.88e6, primary_damping: 4e3,
              hertz: {wheel_radius: 0.43, rail_profile_radius: 0.3, E: 2.1e11, poisson: 0.3}}
    rail_surface: {kind: unimodal, depth: 1.0e-4, length: 1.0, start: 31.3}
    track_length: 64.8
sweep:
  analyses.time_domain.rail_surface.kind: [unimodal, bimodal]
  analyses.time_domain.rail_surface.start: [31.3, 31.6]     # above S3; mid-span S3-S4
  analyses.time_domain.rail_surface.depth: [1.0e-4, 3.0e-4, 5.0e-4]
