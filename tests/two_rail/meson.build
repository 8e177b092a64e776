# tests/two_rail — the two-rail track (src/track) against the one-rail model, closed forms and
# an own long finite model (trfm.c: both rails, sleepers as exact beam elements; it uses no
# library code). trt.h: the shared helpers and the standard two-rail track.
trfm_lib = static_library('fttrfm', 'trfm.c', dependencies : [m_dep, lapacke_dep, lapack_dep],
  include_directories : [inc])
foreach t : ['single', 'sleeper', 'finite', 'bad', 'seeds', 'analysis', 'count', 'moving']
  test('tr_' + t, executable('test_tr_' + t, 'test_tr_' + t + '.c', dependencies : floqtrack_dep,
    link_with : trfm_lib, include_directories : test_common_inc), suite : 'two_rail',
    timeout : 600)
endforeach
