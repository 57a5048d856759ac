# flightstand - a workbench for active thrust stands (Kroeger 1964).
project('flightstand', 'c',
  version : '0.1.0',
  license : 'GPL-3.0-or-later',
  meson_version : '>= 0.63',
  default_options : ['c_std=c11', 'warning_level=2', 'buildtype=debugoptimized'])

cc = meson.get_compiler('c')
add_project_arguments('-D_POSIX_C_SOURCE=200809L', language : 'c')

# Dependencies, declared once; each target links only what it uses.
# The libraries of the core and the binary are linked from their static
# archives where Debian ships them (option static_deps): a process then
# starts without relocating seven shared objects, about 3 ms of every
# short `flightstand run` on the 2-core VM (bench/bench-discrete;
# docs/discrete.md, Speed: a firing in milliseconds, as a whole process).  PLplot and MPI
# stay shared, in the modules of ui/module.
m_dep = cc.find_library('m', required : false)
static_deps = get_option('static_deps')
fs_deps = {}
foreach name : ['gsl', 'libfyaml', 'ncursesw', 'zlib', 'jansson']
  d = dependency(name, static : true, required : false)
  if not static_deps or not d.found()
    d = dependency(name)
  endif
  fs_deps += {name : d}
endforeach
gsl_dep = fs_deps['gsl']
fyaml_dep = fs_deps['libfyaml']
ncursesw_dep = fs_deps['ncursesw']
zlib_dep = fs_deps['zlib']
jansson_dep = fs_deps['jansson']
nlopt_dep = dependency('nlopt')
# NLopt's headers only: src/base/nloptdl.c opens libnlopt.so.0 on first use
nlopt_headers = nlopt_dep.partial_dependency(compile_args : true, includes : true)
# libdl (glibc >= 2.34 has it in libc): for nloptdl.c and ui/module
dl_lib = cc.find_library('dl', required : false)
threads_dep = dependency('threads')
plplot_dep = dependency('plplot')
sundials = []
foreach name : ['sundials_cvode', 'sundials_nvecserial', 'sundials_sunmatrixdense',
                'sundials_sunlinsoldense']
  d = cc.find_library(name, static : true, required : false)
  if not static_deps or not d.found()
    d = cc.find_library(name)
  endif
  sundials += d
endforeach
cvode_dep = declare_dependency(dependencies : sundials)
cmocka_dep = dependency('cmocka', required : get_option('tests'))
# MPI only reaches the fs-mpi.so module (ui/cli/cli_mpi_impl.c, loaded by
# ui/cli/cli_mpi.c on first use); the core never sees it.
mpi_dep = dependency('mpi', language : 'c', required : get_option('mpi'))

if get_option('fuzz')
  # coverage for libFuzzer in every object; the harnesses link the fuzzer
  add_project_arguments('-fsanitize=fuzzer-no-link', language : 'c')
endif

# The shipped models and presets, in their FHS place
# (PREFIX/share/flightstand/{models,presets}): the presets' relative
# model: paths hold there as in the tree, and an installed flightstand
# finds its default preset there (fs_data_dir reaches the binary as
# FS_DATA_DIR, ui/cli/util.c's cli_default_preset).
fs_data_dir = get_option('prefix') / get_option('datadir') / 'flightstand'
install_subdir('models', install_dir : get_option('datadir') / 'flightstand')
install_subdir('presets', install_dir : get_option('datadir') / 'flightstand')
install_subdir('tour', install_dir : get_option('datadir') / 'flightstand')

subdir('src')
subdir('ui')
if get_option('tests')
  subdir('tests')
endif
if get_option('tests') or get_option('fuzz')
  subdir('tests/fuzz')
endif
subdir('bench')
