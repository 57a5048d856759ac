# files: files and formats: the file-format table, the one thrust-curve
# parser, its lint, a YAML node's position, the tour. Links only the
# layer below it (base) and outside libraries.
fs_files_sources = files(
  'curvefile.c',
  'format.c',
  'lint.c',
  'tour.c',
  'yamlpos.c',
)
fs_files_deps = [fs_base_dep, fyaml_dep]
fs_files_lib = static_library('fs_files', fs_files_sources,
  include_directories : fs_src_inc, implicit_include_directories : false,
  dependencies : fs_files_deps)
fs_files_dep = declare_dependency(link_with : fs_files_lib,
  include_directories : fs_src_inc, dependencies : fs_files_deps)
fs_layers += {'files' : [fs_files_lib, fs_files_deps]}
