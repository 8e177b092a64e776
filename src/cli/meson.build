floqtrack_exe = executable('floqtrack', files('main.c'),
  dependencies : [floqtrack_dep],
  install : true)
install_man('floqtrack.1')
install_data('floqtrack.bash-completion', rename : 'floqtrack',
  install_dir : get_option('datadir') / 'bash-completion' / 'completions')
