# tests/output: tables and CSV, atomic writes, commit sets, number formatting, plots.
foreach name : ['numfmt', 'table', 'atomic', 'stage', 'plot', 'sha256', 'message']
  exe = executable('test_output_' + name, files('test_' + name + '.c'),
    dependencies : floqtrack_dep, include_directories : test_common_inc)
  test('output_' + name, exe, suite : 'output', timeout : 120,
    env : {'FLOQTRACK_PLOTS_DIR' : ''})
endforeach

# meson test -C BUILD --benchmark --suite output
bench_table = executable('bench_output_table', files('bench_table.c'),
  dependencies : floqtrack_dep, include_directories : test_common_inc)
benchmark('output_table_write', bench_table, suite : 'output',
  args : [meson.current_build_dir()])
