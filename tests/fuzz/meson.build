# tests/fuzz: libFuzzer harnesses (docs/robustness.md).  Every build replays the seed
# corpora and the regression inputs through each harness (replay.c, no
# clang needed); with -Dfuzz=true (scripts/fuzz.sh, clang-14) each harness
# is also built as a libFuzzer binary.
fuzz_inc = include_directories('.')

# A harness of the CLI's parsers links ui/cli's static library (fs_cli),
# the same objects the flightstand binary links.
src = meson.project_source_root()
fuzz_targets = {
  'preset' : [[], ['corpus/preset', 'regress/preset']],
  'set' : [[], ['corpus/set', 'regress/set']],
  'thrust' : [[], ['corpus/thrust']],
  'points' : [[], ['corpus/points']],
  'lint' : [[], ['corpus/lint']],
  'poly' : [[fs_cli_dep], ['corpus/poly', 'regress/poly']],
  'keys' : [[], ['corpus/keys', 'regress/keys']],
  'proto' : [[], ['corpus/proto']],
  'livelog' : [[], ['corpus/livelog', 'regress/livelog']],
}
fuzz_c_args = ['-DFS_FUZZ_PRESET="' + src / 'presets/kroeger-ch7.yaml' + '"']
foreach name, t : fuzz_targets
  dirs = []
  foreach d : t[1]
    dirs += meson.current_source_dir() / d
  endforeach
  replay = executable('fuzz-' + name + '-replay', 'fuzz_' + name + '.c', 'replay.c',
    include_directories : fuzz_inc, c_args : fuzz_c_args,
    dependencies : [flightstand_dep, fs_tui_dep, fs_plot_dep, jansson_dep] + t[0])
  test('fuzz-replay-' + name, replay, args : dirs, suite : 'fuzz', timeout : 120)
  if get_option('fuzz')
    executable('fuzz-' + name, 'fuzz_' + name + '.c',
      include_directories : fuzz_inc, c_args : fuzz_c_args,
      link_args : ['-fsanitize=fuzzer'],
      dependencies : [flightstand_dep, fs_tui_dep, fs_plot_dep, jansson_dep] + t[0])
  endif
endforeach
