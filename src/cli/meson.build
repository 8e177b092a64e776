floqtrack_exe = executable('floqtrack', files('main.c', 'write.c', 'report.c', 'optimise.c'),
  dependencies : floqtrack_dep,
  install : true)
