ft_sources += files('cell.c', 'foundation.c', 'loss_law.c')
