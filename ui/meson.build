subdir('plot')
subdir('tui')
subdir('cli')
