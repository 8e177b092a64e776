# tests/study — study files: shipped studies, the loader's rules, the bad-input corpus, and
# the CLI's handling of bad studies.
study_test_deps = [floqtrack_dep]

test('study_load', executable('test_study_load', 'test_load.c',
  dependencies : study_test_deps, include_directories : test_common_inc), suite : 'study')

test('study_shipped', executable('test_study_shipped', 'test_shipped.c',
  dependencies : study_test_deps, include_directories : test_common_inc),
  args : [meson.project_source_root() / 'studies'], suite : 'study')

test('study_bad', executable('test_study_bad', 'test_bad.c',
  dependencies : study_test_deps, include_directories : test_common_inc),
  args : [meson.current_source_dir() / 'bad'], suite : 'study')

# The library's enum names and request defaults, which the loader uses.
test('study_names', executable('test_study_names', 'test_names.c',
  dependencies : study_test_deps, include_directories : test_common_inc), suite : 'study')

# Adversarial input: huge key paths, directives, invalid UTF-8, FIFOs and devices as data files.
test('study_hardening', executable('test_study_hardening', 'test_hardening.c',
  dependencies : study_test_deps, include_directories : test_common_inc), suite : 'study',
  timeout : 120)

# floqtrack run BAD -o OUT: exit 2, one line on stderr naming the file, no OUT created.
study_sh = find_program('sh')
test('study_cli_bad', study_sh,
  args : [files('cli_bad.sh'), floqtrack_exe, meson.current_source_dir() / 'bad'],
  suite : ['study', 'cli'], timeout : 120)

# Out-of-memory at every allocation of a load (run it with -Db_sanitize=address to catch
# leaks on those paths).
test('study_nomem', executable('test_study_nomem', 'test_nomem.c',
  dependencies : study_test_deps, include_directories : test_common_inc,
  link_args : ['-Wl,--wrap=malloc', '-Wl,--wrap=calloc', '-Wl,--wrap=realloc']),
  suite : 'study', timeout : 120)

# floqtrack check refuses what run refuses on input grounds: defects against their supports.
test('study_check_defects', study_sh,
  args : [files('check_defects.sh'), floqtrack_exe, meson.project_source_root()],
  suite : ['study', 'cli'], timeout : 120)

# The unit of a swept key's column (the key descriptors' units).
test('study_key_units', executable('test_study_key_units', 'test_key_units.c',
  dependencies : study_test_deps, include_directories : test_common_inc), suite : 'study')
