floqtrack_exe = executable('floqtrack', files('main.c'),
  dependencies : [floqtrack_tool_dep],
  install : true)
# floqtrack under mpirun: the same tool with src/batch/mpi.c on MPI (floqtrack execs it when it
# finds a launcher's environment; its mpi.o takes the place of the library's stubs)
if mpi_dep.found()
  floqtrack_mpi_exe = executable('floqtrack-mpi', files('main.c', '../batch/mpi.c'),
    c_args : ['-DFT_BATCH_MPI=1'],
    dependencies : [floqtrack_tool_dep, mpi_dep],
    install : true)
endif
install_man('floqtrack.1')
install_data('floqtrack.bash-completion', rename : 'floqtrack',
  install_dir : get_option('datadir') / 'bash-completion' / 'completions')
