# The git description of the source tree at build time (the version where there is no git).
ft_revision_h = vcs_tag(command : ['git', '-C', meson.project_source_root(), 'describe',
                                   '--always', '--dirty', '--abbrev=12'],
  input : 'ft_revision.h.in', output : 'ft_revision.h',
  fallback : meson.project_version())

floqtrack_exe = executable('floqtrack', files('main.c', 'write.c', 'report.c', 'plots.c',
  'describe.c', 'provenance.c', 'html.c', 'optimise.c', 'sched.c', 'summary.c', 'merge.c', 'mpi.c',
  'check.c', 'message.c'),
  ft_revision_h,
  dependencies : [floqtrack_dep, mpi_dep],
  install : true)
install_man('floqtrack.1')
install_data('floqtrack.bash-completion', rename : 'floqtrack',
  install_dir : get_option('datadir') / 'bash-completion' / 'completions')
