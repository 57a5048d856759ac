#!/usr/bin/env bash
# run.sh - install what is missing, build, and show flightstand on the
# default preset (Kroeger's Figure 7-15).
set -euo pipefail
cd "$(dirname "$0")"
. scripts/setup.sh
fs_install_missing
fs_build build --buildtype=release
FS=build/ui/cli/flightstand
PRESET=presets/kroeger-ch7.yaml
# The TUI is not built yet; until it is, both a terminal and a pipe get the
# headless demo: the stabilizer design and a checked firing.
echo "== flightstand stabilizer --omega 20 --mvm 5.698"
"$FS" stabilizer --omega 20 --mvm 5.698
echo
echo "== flightstand check $PRESET"
"$FS" check "$PRESET"
