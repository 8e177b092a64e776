# src/optimise: design optimisation and calibration with NLopt (include/floqtrack/optimise.h).
ft_sources += files('probe.c', 'variables.c', 'optimise.c', 'fit.c', 'optimise_tables.c',
                    'source.c')
ft_deps += dependency('nlopt')
