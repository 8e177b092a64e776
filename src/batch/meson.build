# src/batch: a study into an output folder (include/floqtrack/batch.h): the cases on worker
# threads and MPI ranks, staged and committed case folders, summaries, shards, check.
ft_sources += files('batch.c', 'sched.c', 'write.c', 'summary.c', 'merge.c', 'mpi.c',
  'optimise.c', 'check.c')
