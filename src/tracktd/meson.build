# Two rails in the time domain (docs/theory-two-rail-time-domain.md): the finite two-rail track
# from the two-rail cell (sleeper super-elements, family split), the wheelset, prescribed forces,
# the analysis. It drives the one-rail time domain's Newmark state and factor (src/timedomain).
ft_sources += files(
  'sleeper_fe.c',
  'mesh.c',
  'assembly.c',
  'plan.c',
  'run.c',
  'wheelset.c',
  'moving.c',
  'force.c',
  'analysis.c',
)
