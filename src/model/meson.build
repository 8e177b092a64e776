ft_sources += files('cell.c')
