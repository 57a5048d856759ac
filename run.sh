#!/usr/bin/env bash
# run.sh - install what is missing, build, and open flightstand on the
# default preset (Kroeger's Figure 7-15): the TUI on a terminal, a headless
# demo otherwise.
set -euo pipefail
cd "$(dirname "$0")"
. scripts/setup.sh
fs_install_missing
fs_build build --buildtype=release
FS=build/ui/cli/flightstand
PRESET=presets/kroeger-ch7.yaml
if [ -t 0 ] && [ -t 1 ]; then
	exec "$FS" tui "$PRESET"
fi
echo "== no terminal: the headless demo (run ./run.sh in a terminal for the TUI)"
echo "== flightstand stabilizer --omega 20 --mvm 5.698"
"$FS" stabilizer --omega 20 --mvm 5.698
echo
echo "== flightstand check $PRESET"
"$FS" check "$PRESET"
