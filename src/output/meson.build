ft_sources += files()
