title: Seed 001 (Yang et al. 2021, Table 1, Figs 10 and 16) - a bimodal dip at mid-span S3-S4 over intact and over hanging sleepers S3-S5, 250 km/h
# The track, wheel and dips of 001-contact-vs-depth.yaml: the bimodal dip of depth 0.1, 0.3 and
# 0.5 mm in the middle of the span S3-S4 (sleepers 53 and 54 here), first on intact sleepers,
# then with the hanging sleepers of the paper's Table 1 (1 MGT of traffic): the uneven
# settlement of the ballast under S3, S4 and S5 is the gap each sleeper hangs over (S3 0.44,
# 0.72, 1.67 mm; S4 0.50, 1.24, 2.04 mm; S5 0.01, 0.52, 1.08 mm for the three depths). The cases
# pair a depth with its sleepers (zip).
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
    rail_surface: {kind: bimodal, depth: 1.0e-4, length: 1.0, start: 31.6}
    track_length: 64.8
sweep:
  zip: true
  analyses.time_domain.rail_surface.depth: [1.0e-4, 3.0e-4, 5.0e-4, 1.0e-4, 3.0e-4, 5.0e-4]
  defects:
    - []
    - []
    - []
    - [{sleeper: 53, kind: hanging, gap: 0.44e-3}, {sleeper: 54, kind: hanging, gap: 0.50e-3},
       {sleeper: 55, kind: hanging, gap: 0.01e-3}]
    - [{sleeper: 53, kind: hanging, gap: 0.72e-3}, {sleeper: 54, kind: hanging, gap: 1.24e-3},
       {sleeper: 55, kind: hanging, gap: 0.52e-3}]
    - [{sleeper: 53, kind: hanging, gap: 1.67e-3}, {sleeper: 54, kind: hanging, gap: 2.04e-3},
       {sleeper: 55, kind: hanging, gap: 1.08e-3}]
