# engines: the engines that run many firings: sweeps, tuning, Monte
# Carlo and its sampler, stand against flight. Links only the layer
# below it (analysis) and outside libraries.
fs_engines_sources = files(
  'fidelity.c',
  'mc.c',
  'sweep.c',
  'tune.c',
  'uncertainty.c',
)
fs_engines_deps = [fs_analysis_dep, gsl_dep, nlopt_headers, threads_dep, m_dep]
fs_engines_lib = static_library('fs_engines', fs_engines_sources,
  include_directories : fs_src_inc, implicit_include_directories : false,
  dependencies : fs_engines_deps)
fs_engines_dep = declare_dependency(link_with : fs_engines_lib,
  include_directories : fs_src_inc, dependencies : fs_engines_deps)
fs_layers += {'engines' : [fs_engines_lib, fs_engines_deps]}
