test('run_studies', find_program('run_studies.sh'),
  args : [floqtrack_exe, meson.project_source_root(), run_study_exe], suite : ['cli'], timeout : 900,
  env : ['GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2,-FMA,-AVX512F,-AVX'])
test('figures_doc', find_program('figures_doc.sh'),
  args : [floqtrack_exe, meson.project_source_root()], suite : ['cli'])
# Studies at scale and output integrity (issues 12, 10); with the mpi feature also mpirun -np 2.
scale_args = [floqtrack_exe, meson.project_source_root()]
mpirun = find_program('mpirun', required : false)
if mpi_dep.found() and mpirun.found()
  scale_args += [mpirun.full_path()]
endif
test('scale', find_program('scale.sh'), args : scale_args, suite : ['cli'], timeout : 300)
# Kills at spread-out moments of a run with plots, a full disk at many points (tmpfs, as root),
# concurrent runs (issue 10 "fault tests"); FT_FAULT_KILLS sets the number of kills (8).
test('faults', find_program('faults.sh'), args : [floqtrack_exe, meson.project_source_root()],
  suite : ['cli'], timeout : 300, is_parallel : false)
# Every reproducer of issue 10 (crashes, hangs, messages, --data-root) through the CLI.
test('reproducers', find_program('reproducers.sh'),
  args : [floqtrack_exe, meson.project_source_root()], suite : ['cli'], timeout : 300)
# report.html in headless Chromium (tools/setup installs it): loads without errors, every image
# renders, every link points to a file that exists.
test('report_page', find_program('report_page.sh'),
  args : [floqtrack_exe, meson.project_source_root()], suite : ['cli'], timeout : 300)
# Help, man page, completion, exit status 3 (a new user's first commands).
test('cli_help', find_program('cli_help.sh'),
  args : [floqtrack_exe, meson.project_source_root()], suite : ['cli'])
# Every plot of every shipped study rendered, complete, and showing every series of its table.
test('plots', find_program('plots.sh'),
  args : [floqtrack_exe, meson.project_source_root()], suite : ['cli'], timeout : 900)
# The resource budget and check's dry run (issue 10 items 5, 11): the reproducers of
# tests/cli/budget/ refused at their keys, --max-memory, --max-work.
test('budget', find_program('budget.sh'), args : [floqtrack_exe, meson.project_source_root()],
  suite : ['cli'], timeout : 200)
# A whole study folder through ft_batch_run alone (examples/batch_study.c): the CLI's files,
# every CSV byte for byte.
test('batch_run', find_program('batch_run.sh'),
  args : [floqtrack_exe, meson.project_source_root(), batch_study_exe], suite : ['cli'],
  timeout : 300)
