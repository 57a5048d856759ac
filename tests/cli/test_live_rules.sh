#!/usr/bin/env bash
# test_live_rules.sh - what the code of live mode must not contain, read
# from the source (docs/live.md, "The session handle"; docs/hacking.md,
# "Adding a rig backend"):
#   - no volatile flag in src/live/ (requests and states are C11 atomics);
#   - no polling sleep in src/live/: no nanosleep, usleep or sleep call,
#     and a timed condition-variable wait only as the log writer's drain
#     tick (the loop's own clock is rt.c's clock_nanosleep to a deadline);
#   - no comparison with a backend's name ("sim", "replay", "udp") in src/
#     or ui/ outside the registry, src/live/rig.c;
#   - the CLI (`flightstand live`) and the Live screen drive one session
#     handle: each makes the handle's calls, neither calls fs_live_run.
# Each check prints the offending lines when it fails.
#
# usage: tests/cli/test_live_rules.sh path/to/flightstand SOURCE_ROOT
. "$(dirname "$0")/lib.sh" live-rules "$@"

# check NAME PATTERN FILES...: passes when grep -nE PATTERN finds nothing
check() {
	local name=$1 pat=$2
	shift 2
	local hits
	hits=$(grep -nE -- "$pat" "$@" 2>/dev/null)
	if [ -z "$hits" ]; then pass "$name"; else flunk "$name" "$hits"; fi
}

live_src=$(ls src/live/*.c src/live/*.h)
check "src/live: no volatile flag (C11 atomics instead)" \
	'volatile[[:space:]]+(const[[:space:]]+)?(int|bool|_Bool|long|char|sig_atomic_t|unsigned[[:space:]]+int)[[:space:]]*\*?[[:space:]]*[a-z_]+[[:space:]]*[;,)=]' $live_src
check "src/live: no polling sleep (nanosleep, usleep, sleep)" \
	'(^|[^_a-z])(nanosleep|usleep|sleep)[[:space:]]*\(' $live_src
check "src/live: a timed condition wait only in the log writer's drain tick" \
	'pthread_cond_timedwait' $(ls src/live/*.c | grep -v '/livelog\.c$')
check "src/live: no condition variable or lock on the loop's side (rt_main, cycle, push, fire_step)" \
	'pthread_(mutex|cond)_' <(sed -n '/^\/\* -* the loop thread \*\//,/^\/\* -* the writer.s side \*\//p' src/live/live.c)

front=$(ls src/*/*.c ui/*/*.c | grep -v '^src/live/rig\.c$')
check "src and ui: no strcmp on a rig backend's name outside the registry (rig.c)" \
	'str(n)?(case)?cmp[[:space:]]*\([^;]*"(sim|replay|udp)[:"]' $front
check "src and ui: no backend's ops compared or named outside the registry's users" \
	'(==|!=)[[:space:]]*&fs_rig_(sim|replay|udp)_ops' $front

for f in ui/cli/cmd_live.c ui/tui/screen_live.c; do
	missing=""
	for call in fs_live_create fs_live_start fs_live_arm fs_live_fire fs_live_abort fs_live_wait fs_live_get_result fs_live_free; do
		grep -qE "$call(_as)?\(" "$f" || missing="$missing $call" # fs_live_abort_as counts as the abort
	done
	grep -q "fs_live_run(" "$f" && missing="$missing (calls fs_live_run)"
	if [ -z "$missing" ]; then pass "$f drives the session handle (create, start, arm, fire, abort, wait, result, free)"
	else flunk "$f drives the session handle" "missing:$missing"; fi
done
grep -q "pthread_create" ui/tui/screen_live.c &&
	flunk "the Live screen starts no thread of its own" "$(grep -n pthread_create ui/tui/screen_live.c)" ||
	pass "the Live screen starts no thread of its own"

finish
