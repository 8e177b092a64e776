# tests/moving_periodic — a moving load on the periodic track (docs/theory-moving-periodic.md).
# The tests include the module's internal hooks (src/moving/periodic.h) and GSL, both provided
# by floqtrack_dep.
foreach t : ['test_mp_vzero', 'test_mp_continuous', 'test_mp_periodicity', 'test_mp_symmetry',
             'test_mp_internal', 'test_mp_layouts', 'test_mp_profile', 'test_mp_maxwell',
             'test_mp_supercritical']
  exe = executable(t, t + '.c', dependencies : floqtrack_dep,
    include_directories : test_common_inc)
  test(t, exe, suite : 'moving_periodic', timeout : 300)
endforeach

# The command line's periodic_oscillating.csv against the library and the stationary receptance.
test('test_mp_cli', executable('test_mp_cli', 'test_mp_cli.c', dependencies : floqtrack_dep,
    include_directories : test_common_inc),
  args : [floqtrack_exe], suite : ['moving_periodic', 'cli'], timeout : 120)

# A table asked for and not computed (the Maxwell law, an undamped track): run.json and the
# printed summary say which and why.
test('test_mp_skipped', executable('test_mp_skipped', 'test_mp_skipped.c',
    dependencies : [floqtrack_dep, jsonc_dep], include_directories : test_common_inc),
  args : [floqtrack_exe], suite : ['moving_periodic', 'cli'], timeout : 120)
