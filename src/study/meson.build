# src/study — study files (YAML) to ft_study; see docs/study-format.md.
ft_sources += files(
  'cell.c',
  'data_path.c',
  'diag.c',
  'key_units.c',
  'load.c',
  'path.c',
  'schema.c',
  'schema_analyses.c',
  'schema_core.c',
  'schema_model.c',
  'schema_td.c',
  'schema_track.c',
  'schema_optimise.c',
  'study_json.c',
  'yaml.c',
)
