# libflightstand: the shared core.  Never prints, never includes curses.
fs_sources = files(
  'analysis/loop.c',
  'analysis/margins.c',
  'analysis/modes.c',
  'analysis/psd.c',
  'analysis/rlocus.c',
  'analysis/routh.c',
  'analysis/standloop.c',
  'config.c',
  'fastops.c',
  'integrate.c',
  'lint.c',
  'model.c',
  'preset.c',
  'run.c',
  'stabilizer.c',
  'sweep.c',
  'status.c',
  'system.c',
  'thrust.c',
  'tune.c',
)
libflightstand = static_library('flightstand', fs_sources,
  include_directories : include_directories('.', 'analysis'),
  dependencies : [gsl_dep, fyaml_dep, cvode_dep, nlopt_dep, threads_dep, m_dep])
flightstand_dep = declare_dependency(link_with : libflightstand,
  include_directories : include_directories('.', 'analysis'),
  dependencies : [gsl_dep, fyaml_dep, cvode_dep, nlopt_dep, threads_dep, m_dep])
