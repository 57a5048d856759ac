# One test executable per module; paths of models/ and presets/ reach the
# tests through a generated header.
# The sanitizer build skips the tests that build a plain tree of their own.
sanitized = get_option('b_sanitize') != 'none'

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
  'field',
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
  'rig',
  'rlocus',
  'routh',
  'safefile',
  'save',
  'stabilizer',
  'stand',
  'sweep',
  'thrust',
  'tour',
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

subdir('layers')

# docs/presets.md's field tables are generated from src/model/field.c: the test
# fails when they drift (`field-doc --update docs/presets.md` rewrites them)
field_doc_exe = executable('field-doc', 'field_doc.c', dependencies : [flightstand_dep])
test('field-doc', field_doc_exe,
  args : ['--check', meson.project_source_root() / 'docs' / 'presets.md'],
  suite : 'unit')

# docs/hacking.md's preset-field recipe, applied to a scratch copy of the
# tree and built there (some two minutes): the new field read, --set,
# refused, saved and listed with only its member and its row added
# (it builds its own plain tree: once, in the plain build's suite)
if not sanitized
  test('field-recipe', find_program('bash'),
    args : [files('field_recipe.sh'), meson.project_source_root()],
    suite : 'unit', timeout : 900, is_parallel : false)
endif

# The live monitor (docs/live-protocol.md): its own executable, linked with the
# allocator wrapped (-Wl,--wrap) to show that feeding it allocates nothing.
test('monitor', executable('test-monitor', 'test_monitor.c',
    include_directories : test_inc,
    link_args : ['-Wl,--wrap=malloc', '-Wl,--wrap=calloc', '-Wl,--wrap=realloc',
                 '-Wl,--wrap=aligned_alloc'],
    dependencies : [flightstand_dep, cmocka_dep]),
  suite : 'unit', timeout : 120)

# The computer side: its own executable with the allocator wrapped, as
# the monitor's; it runs a dozen sessions on the sim rig.
test('computer', executable('test-computer', 'test_computer.c',
    include_directories : test_inc,
    link_args : ['-Wl,--wrap=malloc', '-Wl,--wrap=calloc', '-Wl,--wrap=realloc',
                 '-Wl,--wrap=aligned_alloc'],
    dependencies : [flightstand_dep, cmocka_dep]),
  suite : 'unit', timeout : 300)

# Identifying the rig (K_om, the servo, the delay) on the sim rig, and a
# firing with what it found.
test('identify', executable('test-identify', 'test_identify.c',
    include_directories : test_inc,
    dependencies : [flightstand_dep, cmocka_dep]),
  suite : 'unit', timeout : 300)

# PLplot's cairo drivers leave fontconfig's and libltdl's caches at exit,
# libfyaml 0.7.12 a commented document's input (tests/lsan.supp says why).
lsan_env = ['LSAN_OPTIONS=suppressions=' + meson.current_source_dir() / 'lsan.supp' +
            ':print_suppressions=0']

# The CLI and the TUI, driven as a user would: real commands, exit codes,
# files, terminals.  Each script takes FLIGHTSTAND SOURCE_ROOT (the cli/
# ones source tests/cli/lib.sh); a row is NAME : [script, suite, timeout s,
# options], the options 'lsan' (PLplot's caches suppressed) and 'serial'
# (a real terminal: not beside another).
shell_tests = {
  'cli' : ['cli/test_cli.sh', 'cli', 300, []],
  'cli-fidelity' : ['cli/test_fidelity.sh', 'cli', 120, []],
  'cli-live' : ['cli/test_live.sh', 'cli', 300, []],
  # live mode over the wire (docs/live-protocol.md): the udp backend
  # against `flightstand rig` on loopback, every injected fault
  'cli-udp' : ['cli/test_udp.sh', 'cli', 600, []],
  # what live mode's code must not contain: volatile flags, polling sleeps,
  # backend names compared outside the registry (docs/live.md)
  # identify the rig (K_om, the servo, the delay) and fire with it
  'cli-identify' : ['cli/test_identify.sh', 'cli', 300, []],
  # live mode's perimeter: files never replaced, numbers from outside
  # checked, signals that end every wait, a log reader that resynchronises
  'cli-live-perimeter' : ['cli/test_live_perimeter.sh', 'cli', 300, []],
  # the perimeter's messages: stdout checked, mc with no sample that ran,
  # the rig's WELCOME and the correlations checked, aliasing refused,
  # refusals and field errors that say what to do, the identified rig
  'cli-perimeter' : ['cli/test_perimeter.sh', 'cli', 300, []],
  'live-rules' : ['cli/test_live_rules.sh', 'cli', 60, []],
  # docs/hacking.md's rig backend recipe, applied to a scratch copy of the
  # tree and built (a few minutes: the whole core and CLI)
  'recipe-rig' : ['cli/test_recipe_rig.sh', 'cli', 1200, ['plain-only']],
  # check for CI pipelines: several presets, JUnit XML, TAP 14, --strict
  'cli-pipelines' : ['cli/test_pipelines.sh', 'cli', 300, []],
  # the pulse case of Figures 7-11/7-12 (docs/physics.md)
  'cli-pulse' : ['cli/test_pulse.sh', 'cli', 120, []],
  # --integrator discrete|cvode on every command that runs firings
  'cli-integrator' : ['cli/test_integrator.sh', 'cli', 180, []],
  # mc, tune --robust and MPI runs of mc and sweep (docs/uncertainty.md)
  'cli-mc' : ['cli/test_mc.sh', 'cli', 300, []],
  # --plot: SVG, PNG and PDF figures checked against their formats' specs
  'cli-plot' : ['cli/test_plot.sh', 'cli', 600, ['lsan']],
  # the loop's figures (bode, nyquist, pzmap, step, margins --plot) and
  # those of modes, psd, fidelity and log: margins read from the plotted
  # points, MATLAB's margin example, legends, sizes
  'cli-figures' : ['cli/test_figures.sh', 'cli', 600, ['lsan']],
  # the classroom tour headless: --list, --step N --dump, its errors
  'cli-tour' : ['cli/test_tour.sh', 'cli', 120, []],
  # PLplot and MPI load only when used (ui/module): what a run maps, and a
  # missing module
  'cli-modules' : ['cli/test_modules.sh', 'cli', 120, ['lsan']],
  # written presets: relative model: paths, NAME.yaml~, split vehicles
  'cli-files' : ['cli/test_files.sh', 'cli', 600, ['lsan']],
  # docs/units.md: units of outside files, holds, small figures
  'cli-units' : ['cli/test_units.sh', 'cli', 120, []],
  # docs/robustness.md's bad-input campaign: safe writes, no hangs, bounded sizes and
  # memory, refused out-of-range answers, file:line:col everywhere
  'robust' : ['cli/test_robust.sh', 'cli', 300, []],
  # the TUI: golden screens of the scripted mode, its files, the real TUI
  # in tmux, and the Live screen (arm, fire, abort on the sim rig)
  'tui-golden' : ['tui/test_golden.sh', 'tui', 300, []],
  # no screen cuts a number: the goldens and every screen at sizes from 80x24
  'tui-cuts' : ['tui/test_scan_cuts.sh', 'tui', 600, []],
  'tui-workbench' : ['tui/test_workbench.sh', 'tui', 600, ['lsan']],
  # the recent presets: kept newest first, Up and Down in the open prompt
  'tui-recent' : ['tui/test_recent.sh', 'tui', 120, []],
  'tui-tmux' : ['tui/test_tmux.sh', 'tui', 120, ['serial']],
  'tui-live' : ['tui/test_tmux_live.sh', 'tui', 180, ['serial']],
  'tui-tour' : ['tui/test_tmux_tour.sh', 'tui', 300, ['serial']],
  'tui-pins' : ['tui/test_tmux_pins.sh', 'tui', 120, ['serial']],
  # docs/hacking.md's recipes applied to a scratch copy, built and used
  # (it builds its own plain tree: once, in the plain build's suite)
  'recipes' : ['recipes/test_recipes.sh', 'recipes', 900, ['plain-only']],
  # README.md and docs/: every transcript re-run, every relative link
  'docs' : ['docs/test_docs.sh', 'docs', 600, ['plain-only']],
}
foreach name, t : shell_tests
  if sanitized and 'plain-only' in t[3]
    continue
  endif
  test(name, find_program('bash'),
    args : [files(t[0]), flightstand_exe, meson.project_source_root()],
    env : 'lsan' in t[3] ? lsan_env : [],
    suite : t[1], timeout : t[2], is_parallel : 'serial' not in t[3])
endforeach

# meson install into a DESTDIR: the FHS places, and the installed binary
# run from / with its installed default preset (plain build only)
if not sanitized
  test('cli-install', find_program('bash'),
    args : [files('cli/test_install.sh'), flightstand_exe, meson.project_source_root(),
            meson.project_build_root()],
    suite : 'cli', timeout : 120)
endif

# The command table: help for every row, --version, suggestions, the
# shared options, and the man page and completion the build wrote.
test('cli-commands', find_program('bash'),
  args : [files('cli/test_commands.sh'), flightstand_exe, meson.project_source_root(),
          meson.project_version(), flightstand_man, flightstand_completion],
  suite : 'cli', timeout : 600)
