# fs_module: finding and loading the shared modules fs-plot.so and
# fs-mpi.so (module.h), so that PLplot and MPI load only when used.
fs_module_dir = get_option('prefix') / get_option('libdir') / 'flightstand'
fs_module_lib = static_library('fs_module', 'module.c',
  c_args : ['-DFS_MODULE_DIR="' + fs_module_dir + '"'],
  include_directories : fs_ui_inc,
  dependencies : [dl_lib])
fs_module_inc = fs_ui_inc
fs_module_dep = declare_dependency(link_with : fs_module_lib,
  include_directories : fs_module_inc,
  dependencies : [dl_lib])
