# The generated version header (include/floqtrack/version.h in the build folder).
version_parts = meson.project_version().split('.')
version_conf = configuration_data()
version_conf.set('VERSION', meson.project_version())
version_conf.set('MAJOR', version_parts[0])
version_conf.set('MINOR', version_parts[1])
version_conf.set('PATCH', version_parts[2])
configure_file(input : 'version.h.in', output : 'version.h', configuration : version_conf,
  install : true, install_dir : get_option('includedir') / 'floqtrack')
