title: Slab track, UIC60 on direct-fixation pads 0.65 m apart (pad to ground)
# A ballastless track: the rail is fastened straight to a concrete slab, taken as rigid ground,
# through soft resilient pads (25 MN/m, loss factor 0.2). No sleeper and no ballast: each
# support is the pad alone. The rail-on-pad resonance sqrt(k / (m_rail P)) / 2 pi (127 Hz)
# is the cut-on of the first passing band; the decay rate is lower than on ballast (soft pads
# couple the rail little to its supports).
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
  pad: {stiffness: 25e6, loss_factor: 0.2}
layout: {kind: classic, spacing: 0.65}
analyses:
  bands: {f_min: 10, f_max: 3000, f_step: 5}
  receptance:
    f_min: 10
    f_max: 3000
    points: 300
