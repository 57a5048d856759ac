# sim: the simulation and its steppers: the sensors' noise, the
# equations, CVODE and its kernels, the exact hold and discrete stepper,
# the live computer, one firing. Links only the layer below it (model)
# and outside libraries.
fs_sim_sources = files(
  'computer.c',
  'discrete.c',
  'expm.c',
  'fastops.c',
  'integrate.c',
  'noise.c',
  'run.c',
  'system.c',
)
fs_sim_deps = [fs_model_dep, cvode_dep, gsl_dep, m_dep]
fs_sim_lib = static_library('fs_sim', fs_sim_sources,
  include_directories : fs_src_inc, implicit_include_directories : false,
  dependencies : fs_sim_deps)
fs_sim_dep = declare_dependency(link_with : fs_sim_lib,
  include_directories : fs_src_inc, dependencies : fs_sim_deps)
fs_layers += {'sim' : [fs_sim_lib, fs_sim_deps]}
