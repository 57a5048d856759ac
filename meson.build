# flightstand - a workbench for active thrust stands (Kroeger 1964).
project('flightstand', 'c',
  version : '0.1.0',
  license : 'GPL-3.0-or-later',
  meson_version : '>= 0.63',
  default_options : ['c_std=c11', 'warning_level=2', 'buildtype=debugoptimized'])

cc = meson.get_compiler('c')
add_project_arguments('-D_POSIX_C_SOURCE=200809L', language : 'c')

# Dependencies, declared once; each target links only what it uses.
m_dep = cc.find_library('m', required : false)
gsl_dep = dependency('gsl')
fyaml_dep = dependency('libfyaml')
nlopt_dep = dependency('nlopt')
ncursesw_dep = dependency('ncursesw')
threads_dep = dependency('threads')
zlib_dep = dependency('zlib')
jansson_dep = dependency('jansson')
plplot_dep = dependency('plplot')
cvode_dep = declare_dependency(dependencies : [
  cc.find_library('sundials_cvode'),
  cc.find_library('sundials_nvecserial'),
  cc.find_library('sundials_sunmatrixdense'),
  cc.find_library('sundials_sunlinsoldense'),
])
cmocka_dep = dependency('cmocka', required : get_option('tests'))
# MPI only reaches the CLI binary (ui/cli/mpi.c); the core never sees it.
mpi_dep = dependency('mpi', language : 'c', required : get_option('mpi'))

if get_option('fuzz')
  # coverage for libFuzzer in every object; the harnesses link the fuzzer
  add_project_arguments('-fsanitize=fuzzer-no-link', language : 'c')
endif

subdir('src')
subdir('ui')
if get_option('tests')
  subdir('tests')
endif
if get_option('tests') or get_option('fuzz')
  subdir('tests/fuzz')
endif
subdir('bench')
