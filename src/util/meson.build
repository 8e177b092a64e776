# src/util: helpers shared by every stage: qsort comparator, stable insertion sort, growing
# arrays, string copy, clock (util.c); the thread's error channel (error.c); dense
# complex LU and real Cholesky (linalg.c); adaptive vector Gauss-Kronrod quadrature
# (quadrature.c); Brent's extremum search (extremum.c); the parallel loop of the sweeps
# (parallel.c, POSIX threads); the data root and the one way to open a data file under it
# (data_root.c).
ft_sources += files('util.c', 'error.c', 'linalg.c', 'quadrature.c', 'extremum.c',
  'parallel.c', 'data_root.c')
