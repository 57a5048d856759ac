# fs_ui_common: what the front ends share above the core: the loader of a
# preset with its command-line overrides (overrides.h).
fs_ui_common_lib = static_library('fs_ui_common', 'overrides.c',
  include_directories : fs_ui_inc,
  dependencies : [flightstand_dep])
fs_ui_common_dep = declare_dependency(link_with : fs_ui_common_lib,
  include_directories : fs_ui_inc,
  dependencies : [flightstand_dep])
