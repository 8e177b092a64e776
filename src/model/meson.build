ft_sources += files('cell.c', 'foundation.c')
