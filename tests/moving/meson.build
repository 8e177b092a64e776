# tests/moving — moving and moving-oscillating loads on a continuous foundation.
foreach t : ['test_moving_eb', 'test_moving_response', 'test_moving_timoshenko', 'test_moving_plan',
     'test_moving_boundaries', 'test_moving_boundary_counts']
  exe = executable(t, t + '.c', dependencies : [floqtrack_dep, lapacke_dep],
    include_directories : test_common_inc)
  test(t, exe, suite : 'moving', timeout : 120)
endforeach
