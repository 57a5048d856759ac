# analysis: stability and spectra: modes, Routh, loops and margins, root
# loci, the stand loop, the sampled loop, TSTI, Fourier, PSD. Links only
# the layer below it (sim) and outside libraries.
fs_analysis_sources = files(
  'fourier.c',
  'loop.c',
  'margins.c',
  'modes.c',
  'psd.c',
  'rlocus.c',
  'routh.c',
  'sampledloop.c',
  'standloop.c',
  'tsti.c',
)
fs_analysis_deps = [fs_sim_dep, gsl_dep, m_dep]
fs_analysis_lib = static_library('fs_analysis', fs_analysis_sources,
  include_directories : fs_src_inc, implicit_include_directories : false,
  dependencies : fs_analysis_deps)
fs_analysis_dep = declare_dependency(link_with : fs_analysis_lib,
  include_directories : fs_src_inc, dependencies : fs_analysis_deps)
fs_layers += {'analysis' : [fs_analysis_lib, fs_analysis_deps]}
