test('run_studies', find_program('run_studies.sh'),
  args : [floqtrack_exe, meson.project_source_root()], suite : ['cli'], timeout : 300)
