test('run_studies', find_program('run_studies.sh'),
  args : [floqtrack_exe, meson.project_source_root()], suite : ['cli'], timeout : 300,
  env : ['GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2,-FMA,-AVX512F,-AVX'])
