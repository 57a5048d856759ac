# tmux_lib.sh - what the tmux tests share, sourced after the script has
# set T (tmux on its own socket) and PANE (its session's name): the
# "ok - NAME" / "not ok - NAME" lines, the pane as text, a bounded wait
# for a line on it, and the pane quoted under a failure.
# shellcheck shell=bash
# the real TUI keeps its recent presets here, in the script's own $TMP
# (set before this is sourced, removed by its trap), never in the user's
export FS_RECENT_FILE="${TMP:?tmux_lib.sh: set TMP first}/recent"
failed=0
pass() { echo "ok - $1"; }
flunk() {
	failed=$((failed + 1)); echo "not ok - $1"
	shift
	for l in "$@"; do echo "#   $l"; done
}
screen() { T capture-pane -p -t "$PANE"; }
# wait_for REGEX [SECONDS]: polls the pane until a line matches.
wait_for() {
	local i n=$(( ${2:-10} * 20 ))
	for ((i = 0; i < n; i++)); do
		screen 2>/dev/null | grep -qE -- "$1" && return 0
		sleep 0.05
	done
	return 1
}
dump_on_fail() { screen 2>/dev/null | sed 's/^/#   | /'; }
