# Each group folder adds its own tests; test programs link the static library.
subdir('bands')
subdir('reference')
subdir('study')
subdir('output')
subdir('moving')
subdir('cli')
subdir('receptance')
subdir('timedomain')
