# Time-domain analysis of the finite track (docs/theory-time-domain.md).
ft_sources += files(
  'element.c',
  'sparse.c',
  'surface.c',
  'hertz.c',
  'names.c',
  'plan.c',
  'mesh.c',
  'assembly.c',
  'newmark.c',
  'maxwell.c',
  'contact.c',
  'vehicle.c',
  'moving.c',
  'autolength.c',
  'start.c',
  'prerun.c',
  'force.c',
  'analysis.c',
  'td_tables.c',
)
# CHOLMOD through pkg-config where the system has it (SuiteSparse 7); SuiteSparse 5 (Debian 12)
# ships no pkg-config file: its headers are in /usr/include/suitesparse.
cholmod_dep = dependency('CHOLMOD', required : false)
if cholmod_dep.found()
  ft_deps += cholmod_dep
else
  ft_deps += declare_dependency(
    include_directories : include_directories('/usr/include/suitesparse', is_system : true),
    dependencies : [cc.find_library('cholmod'), cc.find_library('suitesparseconfig')])
endif
ft_deps += dependency('threads')
