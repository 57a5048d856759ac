# fs_plot: report figures, shared by the CLI (--plot) and the TUI (its
# plot key).  The description of a figure is a static library; the
# drawing through PLplot is the module fs-plot.so (plot_render.c), which
# plot_write loads on first use, so that no other command maps PLplot.
# The module is built beside the flightstand binary (ui/cli/meson.build),
# where module.c looks first.
fs_plot_lib = static_library('fs_plot', 'plot.c',
  include_directories : fs_ui_inc,
  dependencies : [fs_module_dep, flightstand_dep])
fs_plot_dep = declare_dependency(link_with : fs_plot_lib,
  include_directories : fs_ui_inc,
  dependencies : [fs_module_dep, flightstand_dep])
fs_plot_render_src = files('plot_render.c')
fs_plot_inc = fs_ui_inc
