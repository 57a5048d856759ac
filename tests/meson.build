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
  'units',
]
foreach t : unit_tests
  exe = executable('test-' + t, 'test_' + t + '.c',
    include_directories : test_inc,
    dependencies : [flightstand_dep, cmocka_dep])
  # discrete compares ~25 firings with CVODE at rtol 1e-9 (slow under ASan);
  # live runs some 30 sessions on the sim rig, a few on the real clock
  test(t, exe, suite : 'unit', timeout : t == 'discrete' or t == 'live' ? 300 : 30)
endforeach

# The CLI, driven as a user would: real commands, exit codes, files.
test('cli', find_program('bash'),
  args : [files('cli/test_cli.sh'), flightstand_exe, meson.project_source_root()],
  suite : 'cli', timeout : 120)
test('cli-fidelity', find_program('bash'),
  args : [files('cli/test_fidelity.sh'), flightstand_exe, meson.project_source_root()],
  suite : 'cli', timeout : 120)

# The command table: help for every row, --version, suggestions, the
# shared options.
test('cli-commands', find_program('bash'),
  args : [files('cli/test_commands.sh'), flightstand_exe, meson.project_source_root(),
          meson.project_version()],
  suite : 'cli', timeout : 120)
test('cli-live', find_program('bash'),
  args : [files('cli/test_live.sh'), flightstand_exe, meson.project_source_root()],
  suite : 'cli', timeout : 300)

# The pulse case of Figures 7-11/7-12 (docs/physics.md) from the command line.
test('cli-pulse', find_program('bash'),
  args : [files('cli/test_pulse.sh'), flightstand_exe, meson.project_source_root()],
  suite : 'cli', timeout : 120)

# --integrator discrete|cvode on every command that runs firings.
test('cli-integrator', find_program('bash'),
  args : [files('cli/test_integrator.sh'), flightstand_exe, meson.project_source_root()],
  suite : 'cli', timeout : 180)

# The TUI: golden screens of the scripted mode, and the real TUI in tmux.
test('tui-golden', find_program('bash'),
  args : [files('tui/test_golden.sh'), flightstand_exe, meson.project_source_root()],
  suite : 'tui', timeout : 120)
test('tui-tmux', find_program('bash'),
  args : [files('tui/test_tmux.sh'), flightstand_exe, meson.project_source_root()],
  suite : 'tui', timeout : 120, is_parallel : false)

# Issue 9: units of outside files, holds, small figures (CLI).
test('cli-units', find_program('bash'),
  args : [files('cli/test_units.sh'), flightstand_exe, meson.project_source_root()],
  suite : 'cli', timeout : 120)

# Issue 10's bad-input campaign: safe writes, no hangs, bounded sizes and
# memory, refused out-of-range answers, file:line:col everywhere.
test('robust', find_program('bash'),
  args : [files('cli/test_robust.sh'), flightstand_exe, meson.project_source_root()],
  suite : 'cli', timeout : 300)
