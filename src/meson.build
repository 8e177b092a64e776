# Each stage folder appends its sources to ft_sources.
subdir('study')
subdir('model')
subdir('floquet')
subdir('output')
subdir('moving')
