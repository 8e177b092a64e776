# The installed library, headers and pkg-config file serve an outside C (and C++) program.
test('install', find_program('install_test.sh'),
  args : [meson.project_build_root(), meson.project_source_root()], suite : 'install',
  timeout : 180, is_parallel : false)
