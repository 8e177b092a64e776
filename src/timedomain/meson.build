# Time-domain analysis of the finite track (docs/theory-time-domain.md).
ft_sources += files(
  'element.c',
  'sparse.c',
  'surface.c',
  'hertz.c',
  'plan.c',
  'mesh.c',
  'assembly.c',
  'newmark.c',
  'contact.c',
  'vehicle.c',
  'moving.c',
  'force.c',
)
# SuiteSparse 5 (Debian) ships no pkg-config file: headers in /usr/include/suitesparse.
ft_deps += declare_dependency(
  include_directories : include_directories('/usr/include/suitesparse', is_system : true),
  dependencies : [cc.find_library('cholmod'), cc.find_library('suitesparseconfig')])
ft_deps += dependency('threads')
