# tests/optimise — design optimisation and calibration against known optima (NLopt).
# the two that run shipped studies: [name, timeout in s]
foreach t : [['optimise', 120], ['fit', 300]]
  test(t[0], executable('test_' + t[0], 'test_' + t[0] + '.c',
    dependencies : [floqtrack_dep], include_directories : test_common_inc),
    args : [meson.project_source_root() / 'studies'], suite : 'optimise', timeout : t[1])
endforeach
test('fit_study', find_program('fit_study.sh'),
  args : [floqtrack_exe, meson.project_source_root()], suite : ['optimise', 'cli'], timeout : 120)
test('fit_input', executable('test_fit_input', 'test_fit_input.c',
  dependencies : [floqtrack_dep], include_directories : test_common_inc), suite : 'optimise')
test('sweep_optimise', find_program('sweep_optimise.sh'), args : [floqtrack_exe],
  suite : ['optimise', 'cli'])
