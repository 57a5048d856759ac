# tests/fuzz: libFuzzer harnesses (issue 10).  Every build replays the seed
# corpora and the regression inputs through each harness (replay.c, no
# clang needed); with -Dfuzz=true (scripts/fuzz.sh, clang-14) each harness
# is also built as a libFuzzer binary.
fuzz_inc = include_directories('.', '../../ui/cli', '../../ui/tui')

# the CLI's sources with main renamed, so that a harness can call the
# loop parsers (cli_loop.h)
fs_cli_fuzz_lib = static_library('fs_cli_fuzz', cli_sources,
  c_args : ['-Dmain=fs_cli_main_unused', '-DFS_VERSION="' + meson.project_version() + '"'],
  dependencies : [flightstand_dep, fs_tui_dep, fs_plot_dep, jansson_dep])

src = meson.project_source_root()
fuzz_targets = {
  'preset' : [[], ['corpus/preset', 'regress/preset']],
  'set' : [[], ['corpus/set', 'regress/set']],
  'thrust' : [[], ['corpus/thrust']],
  'points' : [[], ['corpus/points']],
  'lint' : [[], ['corpus/lint']],
  'poly' : [[fs_cli_fuzz_lib], ['corpus/poly', 'regress/poly']],
  'keys' : [[], ['corpus/keys', 'regress/keys']],
}
fuzz_c_args = ['-DFS_FUZZ_PRESET="' + src / 'presets/kroeger-ch7.yaml' + '"']
foreach name, t : fuzz_targets
  dirs = []
  foreach d : t[1]
    dirs += meson.current_source_dir() / d
  endforeach
  replay = executable('fuzz-' + name + '-replay', 'fuzz_' + name + '.c', 'replay.c',
    include_directories : fuzz_inc, c_args : fuzz_c_args, link_with : t[0],
    dependencies : [flightstand_dep, fs_tui_dep, fs_plot_dep, jansson_dep])
  test('fuzz-replay-' + name, replay, args : dirs, suite : 'fuzz', timeout : 120)
  if get_option('fuzz')
    executable('fuzz-' + name, 'fuzz_' + name + '.c',
      include_directories : fuzz_inc, c_args : fuzz_c_args, link_with : t[0],
      link_args : ['-fsanitize=fuzzer'],
      dependencies : [flightstand_dep, fs_tui_dep, fs_plot_dep, jansson_dep])
  endif
endforeach
