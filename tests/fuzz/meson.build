# tests/fuzz — libFuzzer targets for the study loader, --set overrides and the data readers
# (issue 10, "checks that stay"). With -Dfuzz=true (clang) they are libFuzzer programs and
# fuzz_run fuzzes each for 20 s from its seeds; in every other build they are linked with
# replay.c and fuzz_corpus runs every seed once, and fuzz_run fuzzes clang's build of them
# (below) or, without clang, says why it is skipped.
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
# In a build that is not a fuzz build (gcc) but where clang can link libFuzzer programs,
# fuzz_run_* fuzz the same targets built by clang in a folder of this build tree of their own
# (clang_build.sh: a -Dfuzz=true build of the three targets, configured once; meson test
# brings it up to date before it runs them, ninja alone does not build it).
clang_prog = find_program('clang', required : false, disabler : false)
fuzz_clang_why = ''
if get_option('fuzz')
  fuzz_clang = false
elif not clang_prog.found()
  fuzz_clang = false
  fuzz_clang_why = 'clang not found (Debian packages clang and libclang-rt-dev)'
else
  probe = run_command(clang_prog, '-fsanitize=fuzzer,address,undefined', files('probe.c'),
    '-o', meson.current_build_dir() / 'probe', check : false)
  fuzz_clang = probe.returncode() == 0
  if not fuzz_clang
    fuzz_clang_why = 'clang cannot link a libFuzzer program (Debian package libclang-rt-dev): ' + probe.stderr().strip().split('\n')[0]
  endif
endif
if fuzz_clang
  fuzz_clang_dir = meson.current_build_dir() / 'clang'
  fuzz_clang_build = custom_target('fuzz_clang_build', output : 'clang.stamp',
    command : [find_program('sh'), files('clang_build.sh'), find_program('meson'), clang_prog,
               meson.project_source_root(), fuzz_clang_dir, '@OUTPUT@'],
    build_always_stale : true, build_by_default : false, console : true)
endif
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
  # 20 s per target, 60 s in all (FT_FUZZ_SECONDS changes it): this build's program in a fuzz
  # build, clang's (above) in any other where clang has libFuzzer; else skipped, saying why.
  if get_option('fuzz')
    run_args = ['libfuzzer', exe]
    run_deps = []
  elif fuzz_clang
    run_args = ['libfuzzer', fuzz_clang_dir / 'tests' / 'fuzz' / 'fuzz_' + name]
    run_deps = [fuzz_clang_build]
  else
    run_args = ['skip:' + fuzz_clang_why, exe]
    run_deps = []
  endif
  test('fuzz_run_' + name, find_program('sh'), args : [fuzz_sh, 'fuzz'] + run_args + seeds,
    depends : run_deps, suite : 'fuzz', timeout : 180, env : fuzz_env)
endforeach
