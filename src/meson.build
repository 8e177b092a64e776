# Each stage folder appends its sources to ft_sources.
ft_sources += files('floqtrack.c')
subdir('study')
subdir('model')
subdir('floquet')
subdir('response')
subdir('output')
subdir('moving')
subdir('timedomain')
