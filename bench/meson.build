bench_bands = executable('bench_bands', 'bench_bands.c', dependencies : floqtrack_dep,
  include_directories : test_common_inc)
bench_moving = executable('bench_moving', 'bench_moving.c', dependencies : floqtrack_dep,
  include_directories : test_common_inc)
bench_receptance = executable('bench_receptance', 'bench_receptance.c',
  dependencies : floqtrack_dep, include_directories : test_common_inc)
bench_time_domain = executable('bench_time_domain', 'bench_time_domain.c',
  dependencies : floqtrack_dep, include_directories : test_common_inc)
bench_moving_periodic = executable('bench_moving_periodic', 'bench_moving_periodic.c',
  dependencies : [floqtrack_dep, dependency('threads')], include_directories : test_common_inc)
bench_optimise = executable('bench_optimise', 'bench_optimise.c', dependencies : floqtrack_dep,
  include_directories : test_common_inc)
bench_two_rail = executable('bench_two_rail', 'bench_two_rail.c', dependencies : floqtrack_dep,
  include_directories : [test_common_inc, include_directories('../tests/two_rail')])
bench_track_time_domain = executable('bench_track_time_domain', 'bench_track_time_domain.c',
  dependencies : floqtrack_dep,
  include_directories : [test_common_inc, include_directories('../tests/two_rail')])
bench_track_moving = executable('bench_track_moving', 'bench_track_moving.c',
  dependencies : floqtrack_dep,
  include_directories : [test_common_inc, include_directories('../tests/two_rail')])
