# tests/receptance — the infinite-track receptance (ft_receptance_eval) against independent
# checks. rtest.c: reporting helpers and an own long finite track model (exact span elements,
# sleeper degrees of freedom, free ends, LAPACKE_zgbsv); it uses no library code.
rtest_lib = static_library('ftrtest', 'rtest.c', dependencies : floqtrack_dep)
rtest_dep = declare_dependency(link_with : rtest_lib, dependencies : floqtrack_dep)

foreach t : ['finite', 'layouts', 'rigid', 'reciprocity', 'winkler', 'supercell', 'invariance',
             'nodes']
  test('rec_' + t, executable('test_rec_' + t, 'test_rec_' + t + '.c', dependencies : rtest_dep),
    suite : 'receptance', timeout : 600)
endforeach
