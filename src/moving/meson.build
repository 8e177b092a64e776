# Moving and moving-oscillating loads (docs/theory-moving.md).
ft_sources += files(
  'continuous.c',
  'branches.c',
  'poly.c',
  'plan.c',
  'periodic.c',
  'analysis.c',
  'moving_tables.c',
)
