floqtrack_exe = executable('floqtrack', files('main.c'),
  dependencies : floqtrack_dep,
  install : true)
