ft_sources += files('analysis.c')
