project('floqtrack', 'c',
  version : '0.1.0',
  license : 'MIT',
  meson_version : '>= 1.0.0',
  default_options : ['c_std=c11', 'warning_level=3', 'buildtype=release', 'b_ndebug=if-release'])

cc = meson.get_compiler('c')

# Dependencies: Debian 12 packages only (see tools/setup).
m_dep = cc.find_library('m', required : true)
fyaml_dep = dependency('libfyaml')
jsonc_dep = dependency('json-c')
lapacke_dep = dependency('lapacke')
lapack_dep = dependency('lapack')
gsl_dep = dependency('gsl')
# binary128 arithmetic's functions (sqrtq, expq): GCC's libquadmath, for the band finder's
# Bloch quadratic in binary128 at shallow dips only (src/floquet/cell_quad.c)
quadmath_dep = cc.find_library('quadmath', required : true)

add_project_arguments('-D_XOPEN_SOURCE=700', language : 'c')
# The same floating-point results on every processor: never fuse a multiply and an add (also
# in the x86-64-v3 clones of the time-domain kernels); ISO C mode has it off already, this
# keeps it so whatever the mode (NLopt's DISABLE_FP_CONTRACT for the same reason).
add_project_arguments('-ffp-contract=off', language : 'c')
# Complex division with range reduction but without the C99 Annex G NaN/inf recovery calls:
# the solver never divides by infinities, and the libgcc fallback dominated its profile.
add_project_arguments(cc.get_supported_arguments('-fcx-fortran-rules'), language : 'c')
# printf-style formats checked harder with both compilers (non-literal formats outside the
# va_list wrappers, which carry format attributes; %n; the two-digit years of strftime).
add_project_arguments(cc.get_supported_arguments('-Wformat=2'), language : 'c')

# glibc's <complex.h> defines CMPLX for GCC only; clang (the fuzz build) has the same builtin.
if not cc.has_header_symbol('complex.h', 'CMPLX', args : ['-std=c11'])
  add_project_arguments('-DCMPLX(x,y)=__builtin_complex((double)(x),(double)(y))', language : 'c')
endif
# -Dfuzz=true (tests/fuzz): every object carries libFuzzer's coverage instrumentation.
if get_option('fuzz')
  if cc.get_id() != 'clang'
    error('-Dfuzz=true needs clang (CC=clang meson setup build-fuzz -Dfuzz=true -Db_sanitize=address,undefined)')
  endif
  add_project_arguments('-fsanitize=fuzzer-no-link', language : 'c')
  add_project_link_arguments('-fsanitize=fuzzer-no-link', language : 'c')
endif

inc = include_directories('include', 'src')
subdir('include/floqtrack')

ft_sources = []
ft_deps = [m_dep, fyaml_dep, jsonc_dep, lapacke_dep, lapack_dep, gsl_dep, quadmath_dep]

conf = configuration_data()
# MPI for the batch layer (src/batch/mpi.c: mpirun -np N floqtrack run ...): meson option mpi.
# Only floqtrack-mpi links MPI (src/cli/meson.build); the library and floqtrack do not.
mpi_dep = dependency('mpi', language : 'c', required : get_option('mpi'))
conf.set10('FT_HAVE_MPI', mpi_dep.found())
conf.set_quoted('FT_SOURCE_PLOTS_DIR', meson.current_source_dir() / 'plots')
conf.set_quoted('FT_INSTALL_PLOTS_DIR', get_option('prefix') / get_option('datadir') / 'floqtrack' / 'plots')
configure_file(output : 'ft_config.h', configuration : conf)
config_inc = include_directories('.')

subdir('src')

libfloqtrack = both_libraries('floqtrack', ft_sources,
  include_directories : [inc, config_inc],
  dependencies : ft_deps,
  version : meson.project_version(),
  soversion : meson.project_version().split('.')[0],
  gnu_symbol_visibility : 'hidden',
  link_args : ['-Wl,--version-script=' + meson.current_source_dir() / 'src' / 'floqtrack.map'],
  link_depends : files('src/floqtrack.map'),
  install : true)

floqtrack_dep = declare_dependency(link_with : libfloqtrack.get_static_lib(),
  include_directories : [inc, config_inc], dependencies : ft_deps)

# The tool (src/cli) links the static archives of the Debian -dev packages (option static_deps,
# auto: when every archive is there): a run then maps 7 shared objects instead of 24, and its
# start-up took 5-7 ms of CPU instead of 15-20 ms (perf stat of `floqtrack --version`, load
# 10-12; the dynamic loader alone 0.6 M cycles instead of 14 M, LD_DEBUG=statistics), a fifth
# of the 10,000-frequency bands run (issue 12). The libraries without an archive stay shared:
# NLopt, METIS (CHOLMOD's orderings; Debian ships libmetis.so.5 without libmetis-dev), libm,
# libc. The library itself (libfloqtrack.so, .a) links its dependencies as before.
ft_libdir = lapack_dep.type_name() == 'pkgconfig' ? lapack_dep.get_variable(pkgconfig : 'libdir') : ''
ft_static_names = [['fyaml', []], ['json-c', []], ['lapacke', []], ['lapack', ['lapack']],
  ['blas', ['blas']], ['gsl', []], ['gslcblas', []], ['cholmod', []], ['amd', []],
  ['camd', []], ['colamd', []], ['ccolamd', []], ['suitesparseconfig', []],
  ['gfortran', []], ['quadmath', []], ['gomp', []]]
ft_static_deps = []
ft_static_ok = not get_option('static_deps').disabled() and ft_libdir != ''
foreach nd : ft_static_names
  if ft_static_ok
    dirs = []
    foreach sub : nd[1]
      dirs += ft_libdir / sub
    endforeach
    lib = cc.find_library(nd[0], static : true, dirs : dirs, required : false)
    ft_static_ok = lib.found()
    ft_static_deps += lib
  endif
endforeach
ft_metis_args = ['-l:libmetis.so.5']
ft_static_ok = ft_static_ok and cc.links('int main(void) { return 0; }', args : ft_metis_args,
  name : 'libmetis.so.5')
if get_option('static_deps').enabled() and not ft_static_ok
  error('static_deps: a static archive (or libmetis.so.5) is missing: see meson-log.txt')
endif
if ft_static_ok
  # the library's objects again, in an archive that carries none of its shared dependencies
  # (linking libfloqtrack.a would add them: symbols then resolve to liblapack.so & co.)
  ft_tool_lib = static_library('floqtrack-tool',
    objects : libfloqtrack.get_static_lib().extract_all_objects(recursive : true))
  floqtrack_tool_dep = declare_dependency(link_with : ft_tool_lib,
    include_directories : [inc, config_inc],
    dependencies : ft_static_deps + [m_dep, dependency('nlopt'), dependency('threads'),
      declare_dependency(link_args : ft_metis_args)])
else
  floqtrack_tool_dep = floqtrack_dep
endif
summary({'static dependencies (the tool)' : ft_static_ok}, section : 'Linking')

install_subdir('include/floqtrack', install_dir : get_option('includedir'),
  exclude_files : ['meson.build', 'version.h.in'])
install_subdir('plots', install_dir : get_option('datadir') / 'floqtrack')

pkg = import('pkgconfig')
pkg.generate(libfloqtrack,
  description : 'Floquet analysis of periodically supported railway track',
  requires_private : ['libfyaml', 'json-c', 'lapacke', 'gsl', 'nlopt'])

subdir('src/cli')
subdir('examples')
# Under the sanitizers (b_sanitize) everything runs 10 to 30 times slower: the slowest tests then
# run a lighter variant (FT_TEST_LIGHT=1, tests/common/ft_test.h ftt_light: fewer frequencies,
# speeds and cases, every code path and every bound kept; meson option test_light), and every
# time limit is 4 times the release one (the light variants measured under AddressSanitizer fit
# in it with a margin), so that `meson test -C build-asan` passes as it is (README, Tests).
ft_sanitized = get_option('b_sanitize') != 'none'
ft_test_light = get_option('test_light').enabled() or (ft_sanitized and get_option('test_light').auto())
add_test_setup('default', is_default : true, timeout_multiplier : ft_sanitized ? 4 : 1,
  env : ['FT_TEST_LIGHT=' + (ft_test_light ? '1' : '0')])
# tests/common/ft_test.h: the check/report helpers and the standard track of tests and benchmarks.
test_common_inc = include_directories('tests/common')
subdir('tests')
subdir('bench')
