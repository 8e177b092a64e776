# src/util: small helpers shared by every stage (qsort comparator, string copy, clock).
ft_sources += files('util.c', 'error.c')
