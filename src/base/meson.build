# base: the base utilities: status codes and errors, units, line
# reading, whole files, the one safe write, SHA-256, NLopt opened on
# first use. Links only outside libraries.
fs_base_sources = files(
  'lines.c',
  'nloptdl.c',
  'safefile.c',
  'sha256.c',
  'status.c',
  'textfile.c',
  'units.c',
)
fs_base_deps = [gsl_dep, nlopt_headers, dl_lib, threads_dep, m_dep]
fs_base_lib = static_library('fs_base', fs_base_sources,
  include_directories : fs_src_inc, implicit_include_directories : false,
  dependencies : fs_base_deps)
fs_base_dep = declare_dependency(link_with : fs_base_lib,
  include_directories : fs_src_inc, dependencies : fs_base_deps)
fs_layers += {'base' : [fs_base_lib, fs_base_deps]}
