floqtrack_exe = executable('floqtrack', files('main.c', 'write.c', 'report.c', 'optimise.c',
  'sched.c', 'summary.c', 'merge.c', 'mpi.c', 'message.c'),
  dependencies : [floqtrack_dep, mpi_dep],
  install : true)
