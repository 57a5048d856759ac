# fs_tui: the ncurses workbench (docs/tui.md), a static library the flightstand
# binary links; it reaches the core only through its headers.
tui_args = []

fs_tui_lib = static_library('fs_tui',
  'apply.c',
  'chart.c',
  'draw.c',
  'edit.c',
  'fieldtext.c',
  'job.c',
  'keymap.c',
  'screens.c',
  'term.c',
  'recent.c',
  'tui.c',
  'tui_tour.c',
  'screen_live.c',
  'screen_model.c',
  'screen_run.c',
  'screen_stability.c',
  'screen_stabilizer.c',
  'screen_sweep.c',
  'screen_thrust.c',
  'sweep_mc.c',
  c_args : tui_args,
  include_directories : fs_ui_inc,
  dependencies : [flightstand_dep, fs_ui_common_dep, fs_plot_dep, ncursesw_dep, threads_dep])
fs_tui_dep = declare_dependency(link_with : fs_tui_lib,
  include_directories : fs_ui_inc,
  dependencies : [flightstand_dep, fs_ui_common_dep, fs_plot_dep, ncursesw_dep, threads_dep])
