# The flightstand binary: main.c, the command table (commands.c) and one
# cmd_NAME.c per command (its handler and its table row).
# (cli_sources is also linked, main renamed, by the tests/fuzz harnesses.)
cli_sources = files(
  'main.c',
  'commands.c',
  'cli_loop.c',
  'cmd_fidelity.c',
  'cmd_fit.c',
  'cmd_live.c',
  'cmd_log.c',
  'cmd_margins.c',
  'cmd_modes.c',
  'cmd_psd.c',
  'cmd_rlocus.c',
  'cmd_routh.c',
  'cmd_run.c',
  'cmd_stabilizer.c',
  'cmd_sweep.c',
  'cmd_thrust.c',
  'cmd_tsti.c',
  'cmd_tune.c',
  'curve.c',
  'json.c')
flightstand_exe = executable('flightstand', cli_sources,
  c_args : ['-DFS_VERSION="' + meson.project_version() + '"'],
  dependencies : [flightstand_dep, fs_tui_dep],
  install : true)
