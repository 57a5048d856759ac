# The bash completion, named after the command as bash-completion looks
# for it, written at build time from the command table.
flightstand_completion = custom_target('flightstand-completion',
  output : 'flightstand',
  command : [flightstand_exe, 'help', '--completion'],
  capture : true,
  build_by_default : true,
  install : true,
  install_dir : get_option('datadir') / 'bash-completion' / 'completions')
