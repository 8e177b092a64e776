test('run_studies', find_program('run_studies.sh'),
  args : [floqtrack_exe, meson.project_source_root(), run_study_exe], suite : ['cli'], timeout : 300,
  env : ['GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2,-FMA,-AVX512F,-AVX'])
test('figures_doc', find_program('figures_doc.sh'),
  args : [floqtrack_exe, meson.project_source_root()], suite : ['cli'])
