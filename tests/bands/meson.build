test('span', executable('test_span', 'test_span.c', dependencies : floqtrack_dep,
  include_directories : test_common_inc), suite : 'bands')
test('bands_invariants', executable('test_bands_invariants', 'test_bands_invariants.c',
  dependencies : floqtrack_dep, include_directories : test_common_inc), suite : 'bands')
test('en15461', executable('test_en15461', 'test_en15461.c', dependencies : floqtrack_dep,
  include_directories : test_common_inc), suite : 'bands')
test('defects', executable('test_defects', 'test_defects.c', dependencies : floqtrack_dep,
  include_directories : test_common_inc), suite : 'bands')
test('band_finding', executable('test_band_finding', 'test_band_finding.c',
  dependencies : floqtrack_dep, include_directories : test_common_inc), suite : 'bands',
  timeout : 120)
test('long_supercell', executable('test_long_supercell', 'test_long_supercell.c',
  dependencies : floqtrack_dep, include_directories : test_common_inc), suite : 'bands',
  timeout : 120)
