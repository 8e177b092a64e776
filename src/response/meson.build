ft_sources += files('analysis.c', 'compare.c')
