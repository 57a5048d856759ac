# The front ends' include root: a header by its folder's name ("tui/tui.h").
fs_ui_inc = include_directories('.')
subdir('common')
subdir('module')
subdir('plot')
subdir('tui')
subdir('cli')
