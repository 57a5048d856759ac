# fs_plot: report figures through PLplot, shared by the CLI (--plot) and
# the TUI (its plot key).
fs_plot_lib = static_library('fs_plot', 'plot.c',
  dependencies : [plplot_dep, m_dep])
fs_plot_dep = declare_dependency(link_with : fs_plot_lib,
  include_directories : include_directories('.'),
  dependencies : [plplot_dep, m_dep])
