# tests/receptance — the infinite-track receptance (ft_receptance_eval) against independent
# checks. rtest.h: reporting helpers (on tests/common/ft_test.h); rtest.c: an own long finite
# track model (exact span elements, sleeper degrees of freedom, free ends, LAPACKE_zgbsv); it
# uses no library code.
rtest_lib = static_library('ftrtest', 'rtest.c', dependencies : floqtrack_dep,
  include_directories : test_common_inc)
rtest_dep = declare_dependency(link_with : rtest_lib, dependencies : floqtrack_dep,
  include_directories : test_common_inc)

foreach t : ['finite', 'layouts', 'rigid', 'reciprocity', 'winkler', 'supercell', 'invariance',
             'nodes', 'missing', 'names', 'defect_modes']
  test('rec_' + t, executable('test_rec_' + t, 'test_rec_' + t + '.c', dependencies : rtest_dep),
    suite : 'receptance', timeout : 600)
endforeach
