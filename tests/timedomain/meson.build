# tests/timedomain — the time-domain module (docs/theory-time-domain.md).
foreach t : ['test_td_elements', 'test_td_frequency', 'test_td_contact',
    'test_td_settlement', 'test_td_trends', 'test_td_hertz', 'test_td_maxwell_force']
  exe = executable(t, t + '.c', dependencies : floqtrack_dep,
    include_directories : test_common_inc)
  test(t, exe, suite : 'timedomain', timeout : 180)
endforeach
test('td_hanging_pitch', executable('test_td_hanging_pitch', 'test_td_hanging_pitch.c',
  dependencies : floqtrack_dep, include_directories : test_common_inc), suite : 'timedomain',
  timeout : 120)
test('td_autolength', executable('test_td_autolength', 'test_td_autolength.c',
  dependencies : floqtrack_dep, include_directories : test_common_inc), suite : 'timedomain',
  timeout : 120)
test('td_progress', executable('test_td_progress', 'test_td_progress.c',
  dependencies : floqtrack_dep, include_directories : test_common_inc), suite : 'timedomain',
  timeout : 60)
test('td_start', executable('test_td_start', 'test_td_start.c',
  dependencies : floqtrack_dep, include_directories : test_common_inc), suite : 'timedomain',
  timeout : 120)
