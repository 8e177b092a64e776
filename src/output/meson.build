# The git description of the source tree at build time (the version where there is no git):
# run.json's provenance (provenance.c).
ft_revision_h = vcs_tag(command : ['git', '-C', meson.project_source_root(), 'describe',
                                   '--always', '--dirty', '--abbrev=12'],
  input : 'ft_revision.h.in', output : 'ft_revision.h',
  fallback : meson.project_version())

# src/output: result tables, atomic writes, commit sets, number formatting, plots; what users
# see of a folder: the plot list (plots.c), a case in words (describe.c), report.html (html.c),
# run.json's provenance (provenance.c), the headline figures as text (report.c), the messages
# to the caller (message.c); their interface is present.h.
ft_sources += files('table.c', 'numfmt.c', 'atomic.c', 'stage.c', 'plot.c', 'outdir.c', 'commit.c',
  'verify.c', 'sha256.c', 'plots.c', 'describe.c', 'html.c', 'provenance.c', 'report.c',
  'message.c')
ft_sources += ft_revision_h
