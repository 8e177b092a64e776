test('span', executable('test_span', 'test_span.c', dependencies : floqtrack_dep,
  include_directories : test_common_inc), suite : 'bands')
test('bands_invariants', executable('test_bands_invariants', 'test_bands_invariants.c',
  dependencies : floqtrack_dep, include_directories : test_common_inc), suite : 'bands')
test('en15461', executable('test_en15461', 'test_en15461.c', dependencies : floqtrack_dep,
  include_directories : test_common_inc), suite : 'bands')
test('defects', executable('test_defects', 'test_defects.c', dependencies : floqtrack_dep,
  include_directories : test_common_inc), suite : 'bands')
# every band whatever the scan, long supercells (issue 16 items 1 and 7)
foreach t : ['band_finding', 'long_supercell']
  test(t, executable('test_' + t, 'test_' + t + '.c', dependencies : floqtrack_dep,
    include_directories : test_common_inc), suite : 'bands', timeout : 120)
endforeach
