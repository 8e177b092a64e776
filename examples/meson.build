# Example programs on the public API only (also used by the tests: tests/cli).
run_study_exe = executable('run_study', 'run_study.c', dependencies : floqtrack_dep)
synthetic_measurement_exe = executable('synthetic_measurement', 'synthetic_measurement.c',
  dependencies : floqtrack_dep)
batch_study_exe = executable('batch_study', 'batch_study.c', dependencies : floqtrack_dep)
