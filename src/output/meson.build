# src/output: result tables, atomic writes, commit sets, number formatting, plots.
ft_sources += files('table.c', 'numfmt.c', 'atomic.c', 'stage.c', 'plot.c', 'outdir.c',
  'verify.c', 'sha256.c')
