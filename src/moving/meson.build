# Moving and moving-oscillating loads (docs/theory-moving.md).
ft_sources += files(
  'continuous.c',
  'causal.c',
  'branches.c',
  'poly.c',
  'plan.c',
  'periodic_green.c',
  'periodic_lattice.c',
  'periodic_integrand.c',
  'periodic_eval.c',
  'periodic_plan.c',
  'periodic_resonances.c',
  'track_moving.c',
  'analysis.c',
  'moving_tables.c',
)
