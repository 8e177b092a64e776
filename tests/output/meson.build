# tests/output: tables and CSV, atomic writes, commit sets, number formatting, plots.
foreach name : ['numfmt', 'table', 'atomic', 'stage', 'plot', 'sha256', 'message']
  exe = executable('test_output_' + name, files('test_' + name + '.c'),
    dependencies : floqtrack_dep, include_directories : test_common_inc)
  test('output_' + name, exe, suite : 'output', timeout : 120,
    env : {'FLOQTRACK_PLOTS_DIR' : ''})
  if name == 'sha256'
    # the portable rounds too, where the processor has the SHA extensions (src/output/sha256.c)
    test('output_sha256_portable', exe, suite : 'output', timeout : 120,
      env : {'FLOQTRACK_PLOTS_DIR' : '', 'FT_SHA256_PORTABLE' : '1'})
  endif
endforeach

# meson test -C BUILD --benchmark --suite output
bench_table = executable('bench_output_table', files('bench_table.c'),
  dependencies : floqtrack_dep, include_directories : test_common_inc)
benchmark('output_table_write', bench_table, suite : 'output',
  args : [meson.current_build_dir()])
