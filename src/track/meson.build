# src/track — two rails on sleepers (rigid bodies or beams) in the frequency domain
# (docs/theory-two-rail.md): the cell, sleeper types, line systems, Bloch waves, bands,
# receptance and its analysis.
ft_sources += files(
  'cell.c',
  'sleeper.c',
  'sleeper_modes.c',
  'line.c',
  'bloch.c',
  'dense.c',
  'floquet.c',
  'count.c',
  'bands.c',
  'receptance.c',
  'analysis.c',
  'tables.c',
)
