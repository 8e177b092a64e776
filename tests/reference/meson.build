# tests/reference — library results vs independent reference implementations.
# refmath.c: own references (libm + LAPACKE only, no library code); test_ref_self checks them
# on their own (it reads the public headers only for tests/common/ft_test.h, its checks).
# refharness.c: glue to the public API. Every other test compares the library.
ref_math = static_library('ftrefmath', 'refmath.c',
  dependencies : [m_dep, lapacke_dep, lapack_dep])
ref_math_dep = declare_dependency(link_with : ref_math,
  dependencies : [m_dep, lapacke_dep, lapack_dep])

test('ref_self', executable('test_ref_self', 'test_ref_self.c', dependencies : ref_math_dep,
  include_directories : [test_common_inc, inc]), suite : 'reference')

ref_harness = static_library('ftrefharness', 'refharness.c',
  dependencies : [ref_math_dep, floqtrack_dep], include_directories : test_common_inc)
ref_dep = declare_dependency(link_with : ref_harness, dependencies : [ref_math_dep, floqtrack_dep],
  include_directories : test_common_inc)

foreach t : ['mead_rigid', 'eb_elastic', 'transfer_matrix', 'pinned_pinned', 'winkler',
             'invariants', 'interior_modes']
  test(t, executable('test_' + t, 'test_' + t + '.c', dependencies : ref_dep),
    suite : 'reference', timeout : 300)
endforeach
