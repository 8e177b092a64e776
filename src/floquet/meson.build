ft_sources += files('span.c', 'cell_solver.c', 'bands.c', 'bands_tables.c', 'receptance.c')
