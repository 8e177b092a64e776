# src/run: the study runner (include/floqtrack/run.h): one case in, tables and figures out.
ft_sources += files('run.c', 'run_track.c', 'run_track_td.c', 'run_track_xc.c', 'history.c',
                   'figures.c', 'run_json.c', 'summary.c', 'estimate.c', 'estimate_track.c',
                   'dryrun.c')
