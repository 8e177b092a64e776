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
ft_deps = [m_dep, fyaml_dep, jsonc_dep, lapacke_dep, lapack_dep, gsl_dep]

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
