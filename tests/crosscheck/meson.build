# tests/crosscheck — the crosscheck analysis (crosscheck.h) on the standard and a bi-periodic
# track. Time limit 600 s: 232 s of wall time in a release build on the shared 2-core machine
# (20 s of CPU); its light variant took 1015 s under AddressSanitizer there (limit x 4).
test('crosscheck', executable('test_crosscheck', 'test_crosscheck.c',
  dependencies : floqtrack_dep), suite : 'crosscheck', timeout : 600)

# The same checks on the track with the causal Maxwell loss law (loss factors as given).
test('crosscheck_maxwell', executable('test_crosscheck_maxwell', 'test_crosscheck_maxwell.c',
  dependencies : floqtrack_dep), suite : 'crosscheck', timeout : 600)
