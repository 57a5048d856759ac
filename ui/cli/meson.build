flightstand_exe = executable('flightstand',
  'main.c', 'cmd_fit.c', 'cmd_margins.c', 'cmd_modes.c', 'cmd_psd.c', 'cmd_routh.c', 'cmd_run.c', 'cmd_stabilizer.c', 'cmd_sweep.c', 'cmd_thrust.c', 'cmd_tsti.c', 'cmd_tune.c', 'json.c',
  dependencies : [flightstand_dep, fs_tui_dep],
  install : true)
