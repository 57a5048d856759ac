# One test executable per module; paths of models/ and presets/ reach the
# tests through a generated header.
test_conf = configuration_data()
test_conf.set_quoted('FS_SOURCE_ROOT', meson.project_source_root())
test_conf.set_quoted('FS_MODELS_DIR', meson.project_source_root() / 'models')
test_conf.set_quoted('FS_PRESETS_DIR', meson.project_source_root() / 'presets')
test_conf.set_quoted('FS_TESTDATA_DIR', meson.current_source_dir() / 'data')
configure_file(output : 'test-config.h', configuration : test_conf)
test_inc = include_directories('.')

unit_tests = [
  'captions',
  'fidelity',
  'discrete',
  'fourier',
  'holds',
  'lint',
  'live',
  'loop',
  'margins',
  'mc',
  'model',
  'modes',
  'preset',
  'psd',
  'pulse',
  'rlocus',
  'routh',
  'safefile',
  'save',
  'stabilizer',
  'stand',
  'sweep',
  'thrust',
  'tsti',
  'tune',
  'udp',
  'units',
]
foreach t : unit_tests
  exe = executable('test-' + t, 'test_' + t + '.c',
    include_directories : test_inc,
    dependencies : [flightstand_dep, cmocka_dep])
  # discrete compares ~25 firings with CVODE at rtol 1e-9 (slow under ASan);
  # live runs some 30 sessions on the sim rig, a few on the real clock;
  # 120 s for the rest: the machine is shared, test_preset loads every byte
  # prefix of every preset and test_mc runs some 4,000 firings
  test(t, exe, suite : 'unit', timeout : t == 'discrete' or t == 'live' ? 300 : 120)
endforeach

# The live monitor (issue 14): its own executable, linked with the
# allocator wrapped (-Wl,--wrap) to show that feeding it allocates nothing.
test('monitor', executable('test-monitor', 'test_monitor.c',
    include_directories : test_inc,
    link_args : ['-Wl,--wrap=malloc', '-Wl,--wrap=calloc', '-Wl,--wrap=realloc',
                 '-Wl,--wrap=aligned_alloc'],
    dependencies : [flightstand_dep, cmocka_dep]),
  suite : 'unit', timeout : 120)

# PLplot's cairo drivers leave fontconfig's and libltdl's caches at exit,
# libfyaml 0.7.12 a commented document's input (tests/lsan.supp says why).
lsan_env = ['LSAN_OPTIONS=suppressions=' + meson.current_source_dir() / 'lsan.supp' +
            ':print_suppressions=0']

# The CLI, driven as a user would: real commands, exit codes, files.
test('cli', find_program('bash'),
  args : [files('cli/test_cli.sh'), flightstand_exe, meson.project_source_root()],
  suite : 'cli', timeout : 300)
test('cli-fidelity', find_program('bash'),
  args : [files('cli/test_fidelity.sh'), flightstand_exe, meson.project_source_root()],
  suite : 'cli', timeout : 120)

# The command table: help for every row, --version, suggestions, the
# shared options.
test('cli-commands', find_program('bash'),
  args : [files('cli/test_commands.sh'), flightstand_exe, meson.project_source_root(),
          meson.project_version(), flightstand_man, flightstand_completion],
  suite : 'cli', timeout : 600)
test('cli-live', find_program('bash'),
  args : [files('cli/test_live.sh'), flightstand_exe, meson.project_source_root()],
  suite : 'cli', timeout : 300)
# Live mode over the wire (docs/live-protocol.md): udp backend against
# `flightstand rig` on loopback, every injected fault.
test('cli-udp', find_program('bash'),
  args : [files('cli/test_udp.sh'), flightstand_exe, meson.project_source_root()],
  suite : 'cli', timeout : 600)

# The pulse case of Figures 7-11/7-12 (docs/physics.md) from the command line.
test('cli-pulse', find_program('bash'),
  args : [files('cli/test_pulse.sh'), flightstand_exe, meson.project_source_root()],
  suite : 'cli', timeout : 120)

# --integrator discrete|cvode on every command that runs firings.
test('cli-integrator', find_program('bash'),
  args : [files('cli/test_integrator.sh'), flightstand_exe, meson.project_source_root()],
  suite : 'cli', timeout : 180)

# mc, tune --robust and MPI runs of mc and sweep (issue 16).
test('cli-mc', find_program('bash'),
  args : [files('cli/test_mc.sh'), flightstand_exe, meson.project_source_root()],
  suite : 'cli', timeout : 300)

# --plot: SVG, PNG and PDF figures checked against their formats' specs.
test('cli-plot', find_program('bash'),
  args : [files('cli/test_plot.sh'), flightstand_exe, meson.project_source_root()],
  env : lsan_env, suite : 'cli', timeout : 600)

# PLplot and MPI load only when used (ui/module): what a run maps, and a
# missing module.
test('cli-modules', find_program('bash'),
  args : [files('cli/test_modules.sh'), flightstand_exe, meson.project_source_root()],
  env : lsan_env, suite : 'cli', timeout : 120)

# Written presets: relative model: paths, NAME.yaml~, split vehicles.
test('cli-files', find_program('bash'),
  args : [files('cli/test_files.sh'), flightstand_exe, meson.project_source_root()],
  env : lsan_env, suite : 'cli', timeout : 600)

# The TUI: golden screens of the scripted mode, and the real TUI in tmux.
test('tui-golden', find_program('bash'),
  args : [files('tui/test_golden.sh'), flightstand_exe, meson.project_source_root()],
  suite : 'tui', timeout : 120)
test('tui-workbench', find_program('bash'),
  args : [files('tui/test_workbench.sh'), flightstand_exe, meson.project_source_root()],
  env : lsan_env, suite : 'tui', timeout : 600)
test('tui-tmux', find_program('bash'),
  args : [files('tui/test_tmux.sh'), flightstand_exe, meson.project_source_root()],
  suite : 'tui', timeout : 120, is_parallel : false)
# The Live screen (issue 14): arm, fire, abort on the sim rig in tmux.
test('tui-live', find_program('bash'),
  args : [files('tui/test_tmux_live.sh'), flightstand_exe, meson.project_source_root()],
  suite : 'tui', timeout : 180, is_parallel : false)

# Issue 9: units of outside files, holds, small figures (CLI).
test('cli-units', find_program('bash'),
  args : [files('cli/test_units.sh'), flightstand_exe, meson.project_source_root()],
  suite : 'cli', timeout : 120)

# Issue 10's bad-input campaign: safe writes, no hangs, bounded sizes and
# memory, refused out-of-range answers, file:line:col everywhere.
test('robust', find_program('bash'),
  args : [files('cli/test_robust.sh'), flightstand_exe, meson.project_source_root()],
  suite : 'cli', timeout : 300)
