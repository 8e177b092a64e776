# tests/fuzz — libFuzzer targets for the study loader, --set overrides and the data readers
# (issue 10, "checks that stay"). With -Dfuzz=true (clang) they are libFuzzer programs and
# fuzz_run fuzzes each for 20 s from its seeds; in every other build they are linked with
# replay.c and fuzz_corpus runs every seed once (and fuzz_run says why it is skipped).
# Seeds: corpus/<target>/ (the issue's reproducers and inputs the fuzzers found) and, for the
# loader, the shipped studies and the bad-input corpus.
fuzz_targets = {
  'study' : [meson.current_source_dir() / 'corpus' / 'study',
             meson.project_source_root() / 'studies',
             meson.project_source_root() / 'tests' / 'study' / 'bad'],
  'set' : [meson.current_source_dir() / 'corpus' / 'set'],
  'data' : [meson.current_source_dir() / 'corpus' / 'data'],
}
fuzz_sh = files('run.sh')
# libfyaml's own leak (lsan.supp) is not floqtrack's
fuzz_env = ['LSAN_OPTIONS=suppressions=' + meson.current_source_dir() / 'lsan.supp']
fuzz_exes = []
foreach name, seeds : fuzz_targets
  if get_option('fuzz')
    exe = executable('fuzz_' + name, 'fuzz_' + name + '.c', dependencies : [floqtrack_dep],
      link_args : ['-fsanitize=fuzzer'])
  else
    exe = executable('fuzz_' + name, 'fuzz_' + name + '.c', 'replay.c',
      dependencies : [floqtrack_dep])
  endif
  fuzz_exes += [exe]
  test('fuzz_corpus_' + name, find_program('sh'),
    args : [fuzz_sh, 'replay', get_option('fuzz') ? 'libfuzzer' : 'replay', exe] + seeds,
    suite : 'fuzz', timeout : 120, env : fuzz_env)
  # 20 s per target, 60 s in all (FT_FUZZ_SECONDS changes it)
  test('fuzz_run_' + name, find_program('sh'),
    args : [fuzz_sh, 'fuzz', get_option('fuzz') ? 'libfuzzer' : 'replay', exe] + seeds,
    suite : 'fuzz', timeout : 180, is_parallel : false, env : fuzz_env)
endforeach
