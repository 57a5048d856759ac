subdir('tui')
subdir('cli')
