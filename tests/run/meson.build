# tests/run — the study runner through the library alone (figures, tables, summaries, failure).
test('runner', executable('test_runner', 'test_runner.c',
  dependencies : [floqtrack_dep], include_directories : test_common_inc),
  args : [meson.project_source_root() / 'studies'], suite : 'run', timeout : 120)
# The one way to fail of every create / plan function, with bad input and out of memory at
# every allocation, and the runner ft_run_case on small cases of shipped studies (run it with
# -Db_sanitize=address to catch leaks on those paths).
test('failure', executable('test_failure', 'test_failure.c',
  dependencies : [floqtrack_dep], include_directories : test_common_inc,
  link_args : ['-Wl,--wrap=malloc', '-Wl,--wrap=calloc', '-Wl,--wrap=realloc']),
  args : [meson.project_source_root() / 'studies'], suite : 'run', timeout : 300)
# Two-rail studies end to end: the loader and the runner against the library called directly,
# and the symmetric rigid track in phase against the one-rail half-sleeper study.
test('run_two_rail', executable('test_run_two_rail', 'test_run_two_rail.c',
  dependencies : [floqtrack_dep, jsonc_dep], include_directories : test_common_inc), suite : 'run',
  timeout : 120)
# A rail surface per rail in the two-rail time domain: [S, S] = S bit for bit, no roll; an
# antisymmetric pair moves the roll family only (to the Hertz contact's second order).
test('run_two_rail_td', executable('test_run_two_rail_td', 'test_run_two_rail_td.c',
  dependencies : [floqtrack_dep], include_directories : test_common_inc), suite : 'run',
  timeout : 120)
# Threads inside one case: every analysis on 1 and 3 threads, bit-identical tables and figures.
# 40-45 s on the 2-core CI machine; the sanitizer run (-t 6) needs ~5x that, and at a load of
# 15 it took over 720 s: the same budget as estimate and failure.
test('threads', executable('test_threads', 'test_threads.c',
  dependencies : [floqtrack_dep], include_directories : test_common_inc),
  args : [meson.project_source_root() / 'studies'], suite : 'run', timeout : 300)
# The estimates (ft_run_estimate) against the measured peak memory and user time of the same
# studies run in child processes (docs/estimates.md).
test('estimate', executable('test_estimate', 'test_estimate.c',
  dependencies : [floqtrack_dep], include_directories : test_common_inc),
  args : [meson.project_source_root() / 'studies'], suite : 'run', timeout : 300)
