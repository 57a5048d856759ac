subdir('module')
subdir('plot')
subdir('tui')
subdir('cli')
