# tests/util — the shared numerical kernels of src/util against closed forms.
foreach t : ['test_extremum', 'test_linalg', 'test_quadrature', 'test_parallel']
  test(t, executable(t, t + '.c', dependencies : floqtrack_dep,
    include_directories : test_common_inc), suite : 'util', timeout : 60)
endforeach
