# fs_cli: the command table (commands.c), the option rows' parser
# (opts.c), the shared helpers (util.c) and one cmd_NAME.c per command
# (its handler and its table row), a static library that the flightstand
# binary (main.c) and the fuzz harnesses (tests/fuzz) link.
fs_cli_lib = static_library('fs_cli',
  'commands.c',
  'opts.c',
  'util.c',
  'cli_loop.c',
  'cli_mpi.c',
  'cmd_bode.c',
  'cmd_fidelity.c',
  'cmd_fit.c',
  'cmd_identify.c',
  'cmd_live.c',
  'cmd_log.c',
  'cmd_margins.c',
  'cmd_mc.c',
  'cmd_modes.c',
  'cmd_psd.c',
  'cmd_pzmap.c',
  'cmd_rig.c',
  'cmd_rlocus.c',
  'cmd_routh.c',
  'cmd_run.c',
  'cmd_stabilizer.c',
  'cmd_sweep.c',
  'cmd_thrust.c',
  'cmd_tour.c',
  'cmd_tsti.c',
  'cmd_tune.c',
  'curve.c',
  'json.c',
  'loopfig.c',
  'report.c',
  c_args : ['-DFS_VERSION="' + meson.project_version() + '"',
            '-DFS_DATA_DIR="' + fs_data_dir + '"',
            '-DFS_BINDIR="' + get_option('bindir') + '"',
            '-DFS_DATADIR_REL="' + get_option('datadir') / 'flightstand' + '"'],
  include_directories : fs_ui_inc,
  dependencies : [flightstand_dep, fs_ui_common_dep, fs_tui_dep, fs_plot_dep, jansson_dep])
fs_cli_dep = declare_dependency(link_with : fs_cli_lib,
  include_directories : fs_ui_inc,
  dependencies : [flightstand_dep, fs_ui_common_dep, fs_tui_dep, fs_plot_dep, jansson_dep])
flightstand_exe = executable('flightstand', 'main.c',
  dependencies : [fs_cli_dep],
  install : true)

# The modules the binary loads when it needs them (ui/module/module.h),
# built beside it, where it looks first: PLplot's figures, and MPI.
fs_plot_module = shared_module('fs-plot', fs_plot_render_src,
  name_prefix : '', include_directories : [fs_plot_inc, fs_module_inc],
  dependencies : [plplot_dep, m_dep],
  install : true, install_dir : fs_module_dir)
if mpi_dep.found()
  fs_mpi_module = shared_module('fs-mpi', 'cli_mpi_impl.c',
    name_prefix : '', include_directories : fs_module_inc,
    dependencies : [mpi_dep],
    install : true, install_dir : fs_module_dir)
endif

# The man page and the bash completion, written at build time from the
# command table by the binary itself (`flightstand help --man`, `help
# --completion`), so they can never disagree with it.
flightstand_man = custom_target('flightstand.1',
  output : 'flightstand.1',
  command : [flightstand_exe, 'help', '--man'],
  capture : true,
  build_by_default : true,
  install : true,
  install_dir : get_option('mandir') / 'man1')
subdir('completion')
