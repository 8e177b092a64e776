# The crosscheck analysis: the time domain against the frequency domain (crosscheck.h).
ft_sources += files('crosscheck.c', 'check_moving.c', 'check_impulse.c',
                    'crosscheck_tables.c', 'track_crosscheck.c', 'track_impulse.c',
                    'track_check_moving.c',
                    'track_xc_tables.c')
