# tests/crosscheck — the crosscheck analysis (crosscheck.h) on the standard and a bi-periodic
# track.
test('crosscheck', executable('test_crosscheck', 'test_crosscheck.c',
  dependencies : floqtrack_dep), suite : 'crosscheck', timeout : 300)
