# libflightstand, the core: never prints, never includes curses.  One
# static library per layer, lowest first, each linking only the layers
# below it (docs/hacking.md, Layout); a header is included by its
# folder's name ("model/config.h") from this one include root.
fs_src_inc = include_directories('.')
fs_layers = {}
subdir('base')
subdir('files')
subdir('model')
subdir('sim')
subdir('analysis')
subdir('engines')
subdir('live')
# The whole core, for the front ends, the tests and the benchmarks.
flightstand_dep = declare_dependency(dependencies : [fs_engines_dep, fs_live_dep])
