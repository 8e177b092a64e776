ft_sources += files('span.c', 'cell_solver.c', 'cell_quad.c', 'count.c', 'edges.c', 'bands.c', 'bands_tables.c', 'receptance.c',
  'defect_modes.c')
