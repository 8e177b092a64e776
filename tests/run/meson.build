# tests/run — the study runner through the library alone (figures, tables, summaries, failure).
test('runner', executable('test_runner', 'test_runner.c',
  dependencies : [floqtrack_dep], include_directories : test_common_inc),
  args : [meson.project_source_root() / 'studies'], suite : 'run', timeout : 120)
