# model: the model and its inputs: masses and links, thrust curves, the
# stabilizer, one scenario (config), the preset vocabulary (field), the
# run metrics' names, the preset in YAML. Links only the layer below it
# (files) and outside libraries.
fs_model_sources = files(
  'config.c',
  'field.c',
  'metric.c',
  'model.c',
  'preset.c',
  'stabilizer.c',
  'thrust.c',
)
fs_model_deps = [fs_files_dep, gsl_dep, fyaml_dep, threads_dep, m_dep]
fs_model_lib = static_library('fs_model', fs_model_sources,
  include_directories : fs_src_inc, implicit_include_directories : false,
  dependencies : fs_model_deps)
fs_model_dep = declare_dependency(link_with : fs_model_lib,
  include_directories : fs_src_inc, dependencies : fs_model_deps)
fs_layers += {'model' : [fs_model_lib, fs_model_deps]}
