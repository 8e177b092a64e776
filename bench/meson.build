bench_bands = executable('bench_bands', 'bench_bands.c', dependencies : floqtrack_dep)
