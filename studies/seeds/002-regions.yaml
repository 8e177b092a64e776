title: Seed 002 (Bogacz et al. 2014, Fig. 2) - regions of the moving oscillating load in the speed-frequency plane, Timoshenko beam with V_G = 0.5
# The moving oscillating load F0 + F cos(omega t) on a Timoshenko beam on a Winkler foundation
# (their eqs 2.1-2.2), undamped as in their figure. Their dimensionless shear wave speed
# V_G = sqrt(k'GA/m) / V_cr, V_cr = (4 c EI / m^2)^(1/4) (eq 2.4), is 0.5 when the foundation
# stiffness is c = 4 (k'GA)^2 / EI: 3.871e10 N/m^2 for the UIC60 section below. The speeds run
# to about twice V_cr (4076 m/s), the frequencies to about ten times omega_0 = sqrt(c / m)
# (4.04 kHz). The section is the paper's "exemplary" beam only through V_G: the paper gives no
# rail; any beam with V_G = 0.5 has the same dimensionless map.
rail:
  beam: timoshenko
  E: 2.1e11
  I: 3.055e-5
  mass: 60.0
  A: 7.69e-3
  G: 8.1e10
  kappa: 0.4
  loss_factor: 0
foundation: {stiffness_per_m: 3.871e10, loss_factor: 0}
layout: {kind: continuous}
analyses:
  moving_load:
    speed:     {min: 0, max: 9000, points: 181, unit: m/s}
    frequency: {min: 0, max: 40000, points: 201}
    F0: 0
    F: 1
    dimensionless: true
