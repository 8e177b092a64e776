# tests/optimise — design optimisation and calibration against known optima (NLopt).
test('optimise', executable('test_optimise', 'test_optimise.c',
  dependencies : [floqtrack_dep], include_directories : test_common_inc),
  args : [meson.project_source_root() / 'studies'], suite : 'optimise', timeout : 120)
test('fit', executable('test_fit', 'test_fit.c',
  dependencies : [floqtrack_dep], include_directories : test_common_inc),
  args : [meson.project_source_root() / 'studies'], suite : 'optimise', timeout : 300)
test('fit_study', find_program('fit_study.sh'),
  args : [floqtrack_exe, meson.project_source_root()], suite : ['optimise', 'cli'], timeout : 120)
test('fit_input', executable('test_fit_input', 'test_fit_input.c',
  dependencies : [floqtrack_dep], include_directories : test_common_inc), suite : 'optimise')
test('sweep_optimise', find_program('sweep_optimise.sh'), args : [floqtrack_exe],
  suite : ['optimise', 'cli'])
