ft_sources += files('analysis.c', 'compare.c', 'receptance_tables.c', 'decay_bands.c',
  'resonances.c')
