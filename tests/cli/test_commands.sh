#!/usr/bin/env bash
# test_commands.sh - the command table (ui/cli/commands.c) as a user meets
# it: `CMD --help` and `help CMD` for every row of the table (a loop over
# `flightstand help --list`, so a new command is covered by itself),
# --version against the meson project version, suggestions for mistyped
# commands and options, and the one parser of the shared options (--set,
# --json, --csv, --mode, --threads) on every command that takes them; every
# option of every command in its usage line, man page and completion;
# --opt=value; the exit-code table in --help, the man page and docs/cli.md.
#
# usage: tests/cli/test_commands.sh path/to/flightstand SOURCE_ROOT VERSION \
#            [MAN_PAGE BASH_COMPLETION]   (the files the build generated)
# Prints "ok - NAME" / "not ok - NAME" per case; exits 1 if any failed.
set -u

if [ $# -ne 3 ] && [ $# -ne 5 ]; then
	echo "usage: $0 FLIGHTSTAND SOURCE_ROOT VERSION [MAN COMPLETION]" >&2
	exit 2
fi
MAN=${4:+$(cd "$(dirname "$4")" && pwd)/$(basename "$4")}
COMPLETION=${5:+$(cd "$(dirname "$5")" && pwd)/$(basename "$5")}
. "$(dirname "$0")/lib.sh" cmd "$@"
VERSION=$3

# bad NAME NEEDLE... -- ARGS...: exit 2, one stderr line with every needle.
bad() {
	local name=$1 why="" needles=()
	shift
	while [ "$1" != "--" ]; do needles+=("$1"); shift; done
	shift
	run_fs "$@"
	[ "$rc" -eq 2 ] || why="exit $rc, expected 2"
	[ -z "$why" ] && [ "$(wc -l <"$TMP/err")" -ne 1 ] && why="stderr is not one line"
	for k in "${needles[@]}"; do
		[ -z "$why" ] && ! grep -qF -- "$k" "$TMP/err" && why="stderr lacks '$k'"
	done
	if [ -z "$why" ]; then pass "$name"; else flunk "$name" "$why" "stderr: $(head -c 300 "$TMP/err")"; fi
}

# --- the table, every row -------------------------------------------------------
run_fs help --list
cp "$TMP/out" "$TMP/list"
rows=$(wc -l <"$TMP/list")
missing=""
for c in tui run check modes routh sweep tune psd margins nichols rlocus thrust \
	tsti fit stabilizer live log help; do
	cut -f1 "$TMP/list" | grep -qx "$c" || missing="$missing $c"
done
if [ "$rc" -eq 0 ] && [ -z "$missing" ]; then
	pass "help --list names every command ($rows rows)"
else
	flunk "help --list names every command" "exit $rc, missing:$missing"
fi

while IFS=$'\t' read -r name synopsis; do
	run_fs "$name" --help
	# The usage paragraph, wrapped for 80 columns, joined back into one line.
	usage=$(sed '/^$/q' "$TMP/out" | tr -s ' \n' '  ' | sed 's/ *$//')
	want=$(echo "usage: flightstand $name $synopsis" | tr -s ' ' ' ' | sed 's/ *$//')
	why=""
	[ "$rc" -eq 0 ] || why="exit $rc"
	[ -z "$why" ] && [ -s "$TMP/err" ] && why="stderr not empty: $(head -c 200 "$TMP/err")"
	[ -z "$why" ] && [ "$usage" != "$want" ] && why="usage is '$usage', want '$want'"
	[ -z "$why" ] && ! grep -q '^options:$' "$TMP/out" && why="no options: section"
	[ -z "$why" ] && ! grep -q '^  --help ' "$TMP/out" && why="--help not listed"
	if [ -z "$why" ]; then pass "$name --help exits 0 with its synopsis"; else flunk "$name --help exits 0 with its synopsis" "$why"; fi
	cp "$TMP/out" "$TMP/help1"
	run_fs help "$name"
	if [ "$rc" -eq 0 ] && cmp -s "$TMP/out" "$TMP/help1"; then
		pass "help $name prints the same as $name --help"
	else
		flunk "help $name prints the same as $name --help" "exit $rc"
	fi
done <"$TMP/list"

# --- every option a command accepts is in its usage, --help, man page and
# completion (all written from the option rows; checked here from outside) --
# The options --help lists are accepted: "CMD OPT [VALUE] --help" reaches
# --help (an option the command does not take is refused before it).
man_section() { # the .SS section of command $1 in the man page
	awk -v c=".SS \"$1\"" '$0 == c {on = 1; next} /^\.S[SH] / {on = 0} on' "$MAN"
}
why=""
while IFS=$'\t' read -r name synopsis; do
	run_fs "$name" --help
	cp "$TMP/out" "$TMP/h.$name"
	usage=$(sed '/^$/q' "$TMP/h.$name" | tr -s ' \n' '  ')
	opts=$(sed '1,/^options:$/d' "$TMP/h.$name" | sed -n 's/^  \(--[a-z0-9-]*\).*/\1/p' | grep -vx -- --help)
	if [ -n "$COMPLETION" ]; then
		comp=" $(bash -c 'source "$1"; COMP_WORDS=(flightstand "$2" -); COMP_CWORD=2; _flightstand; printf "%s " "${COMPREPLY[@]}"' _ "$COMPLETION" "$name") "
		sect=$(man_section "$name" | sed 's/\\-/-/g')
	fi
	for o in $opts; do
		arg=$(sed -n "s/^  $o \([^ ]*\).*/\1/p" "$TMP/h.$name" | head -1)
		# accepted: --help is reached, or the value (x) is what is refused
		run_fs "$name" "$o" ${arg:+x} --help
		{ [ "$rc" -eq 0 ] && head -1 "$TMP/out" | grep -q "^usage: flightstand $name"; } ||
			{ [ "$rc" -eq 2 ] && ! grep -q "unknown option" "$TMP/err"; } ||
			why="$why $name $o: not accepted (exit $rc: $(head -c 120 "$TMP/err"));"
		case " $usage " in *[\ \[\(]"$o"[]\ \|\)]*) ;; *) why="$why $name $o: not in its usage line;" ;; esac
		if [ -n "$COMPLETION" ]; then
			case "$comp" in *" $o "*) ;; *) why="$why $name $o: not in the completion;" ;; esac
			printf '%s\n' "$sect" | grep -q -- "^\.B $o\b" || why="$why $name $o: not in the man page;"
		fi
	done
	# and the other way: the usage line names no option the command lacks
	for o in $(echo "$usage" | grep -o -- '--[a-z][a-z0-9-]*' | sort -u); do
		printf '%s\n' $opts --help | grep -qx -- "$o" || why="$why $name: usage names $o, which --help does not list;"
	done
done <"$TMP/list"
if [ -z "$why" ]; then
	pass "every option of every command is accepted and in its usage line, man page and completion"
else
	flunk "every option of every command is in its usage line, man page and completion" "$why"
fi

# --opt=value is --opt value; a flag takes no value.
run_fs stabilizer --omega 21.5 --mvm 5.698 --json -
cp "$TMP/out" "$TMP/sep"
run_fs stabilizer --omega=21.5 --mvm=5.698 --json=-
if [ "$rc" -eq 0 ] && [ -s "$TMP/out" ] && cmp -s "$TMP/out" "$TMP/sep"; then
	pass "--omega=21.5 --json=- is --omega 21.5 --json -"
else
	flunk "--omega=21.5 --json=- is --omega 21.5 --json -" "exit $rc"
fi
run_fs thrust presets/kroeger-ch7.yaml --set=thrust.peak=5600 --json=-
got=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["peak"])' "$TMP/out" 2>/dev/null)
if [ "$rc" -eq 0 ] && [ "$got" = 5600.0 ] || [ "$got" = 5600 ]; then
	pass "--set=PATH=VALUE splits at the first '=' (thrust.peak=5600)"
else
	flunk "--set=PATH=VALUE splits at the first '='" "exit $rc, peak $got"
fi
run_fs nichols --num 1 --den "1 1" --points=7 --json -
a=$(python3 -c 'import json,sys; print(len(json.load(open(sys.argv[1]))["w_rad_s"]))' "$TMP/out" 2>/dev/null)
cp "$TMP/out" "$TMP/eq"
run_fs nichols --num 1 --den "1 1" --points 7 --json -
if [ "$a" = 7 ] && cmp -s "$TMP/out" "$TMP/eq"; then pass "--points=7 is --points 7 (nichols gives the same 7 points)"; else flunk "--points=7 is --points 7" "got ${a:-none} points"; fi
bad "a flag given =VALUE is refused" "flightstand live: --no-fifo: takes no value" \
	-- live presets/kroeger-ch7.yaml --backend sim --no-fifo=1
bad "--thread=2 names --thread and suggests --threads" "flightstand sweep: --thread: unknown option" \
	"did you mean '--threads'?" -- sweep presets/kroeger-ch7.yaml --thread=2
bad "--rate= with a bad value names the option" "flightstand live: --rate: expected a rate in [1, 1e6] Hz" \
	-- live presets/kroeger-ch7.yaml --backend=sim --rate=0
bad "--json= (an empty value) is a value, not a missing one" "flightstand run: --json: given twice" \
	-- run presets/kroeger-ch7.yaml --json= --json=b
# a value that looks like an option is the option's value, not split
run_fs fit tests/data/no-such.csv --terms=2 --period --5
if [ "$rc" -eq 2 ] && grep -qF -- "--period '--5'" "$TMP/err"; then
	pass "--period --5: the word after an option is its value"
else
	flunk "--period --5: the word after an option is its value" "exit $rc: $(head -c 200 "$TMP/err")"
fi

# --- the exit codes: one table, printed whole by --help, the man page's
# EXIT STATUS and docs/cli.md -------------------------------------------------
run_fs --help
sed -n '/^exit status:$/,$p' "$TMP/out" | tail -n +2 | awk '/^  [0-9]/ {if (c != "") print c "\t" t; c = $1; $1 = ""; t = substr($0, 2); next} {sub(/^ +/, ""); t = t " " $0} END {print c "\t" t}' >"$TMP/exit.help"
codes=$(cut -f1 "$TMP/exit.help" | tr '\n' ' ')
if [ "$codes" = "0 1 2 3 4 5 130 " ]; then
	pass "--help lists the exit codes 0 1 2 3 4 5 130"
else
	flunk "--help lists the exit codes 0 1 2 3 4 5 130" "got: $codes"
fi
if [ -n "$MAN" ]; then
	awk '/^\.SH EXIT STATUS/ {on = 1; next} /^\.SH / {on = 0} on' "$MAN" |
		awk '/^\.TP/ {next} /^\.B / {c = $2; next} c != "" {gsub(/\\-/, "-"); sub(/\.$/, ""); print c "\t" $0; c = ""}' >"$TMP/exit.man"
	if cmp -s "$TMP/exit.help" "$TMP/exit.man"; then
		pass "the man page's EXIT STATUS is --help's table, code for code and word for word"
	else
		flunk "the man page's EXIT STATUS is --help's table" "$(diff "$TMP/exit.help" "$TMP/exit.man" | head -5)"
	fi
fi
sed -n 's/^| `\([0-9]*\)` | \(.*\) |$/\1\t\2/p' docs/cli.md >"$TMP/exit.doc"
if cmp -s "$TMP/exit.help" "$TMP/exit.doc"; then
	pass "docs/cli.md's exit-code table is --help's"
else
	flunk "docs/cli.md's exit-code table is --help's" "$(diff "$TMP/exit.help" "$TMP/exit.doc" | head -5)"
fi

# -h anywhere among a command's arguments is help, not an error.
run_fs sweep presets/kroeger-ch7.yaml --param strut.k=1:2:2 -h
if [ "$rc" -eq 0 ] && head -1 "$TMP/out" | grep -q '^usage: flightstand sweep '; then
	pass "sweep PRESET ... -h prints sweep's help"
else
	flunk "sweep PRESET ... -h prints sweep's help" "exit $rc"
fi

# --- the program ----------------------------------------------------------------
run_fs --version
if [ "$rc" -eq 0 ] && [ "$(cat "$TMP/out")" = "flightstand $VERSION" ]; then
	pass "--version prints the meson project version ($VERSION)"
else
	flunk "--version prints the meson project version" "exit $rc, got '$(cat "$TMP/out")', want 'flightstand $VERSION'"
fi

run_fs --help
if [ "$rc" -eq 0 ] && [ ! -s "$TMP/err" ] && [ "$(grep -c '^  [a-z]' "$TMP/out")" -ge "$rows" ]; then
	pass "--help lists every command on stdout, exit 0"
else
	flunk "--help lists every command on stdout, exit 0" "exit $rc"
fi

run_fs
if [ "$rc" -eq 2 ] && [ ! -s "$TMP/out" ] && grep -q '^usage: flightstand COMMAND' "$TMP/err"; then
	pass "no command off a terminal: usage on stderr, exit 2"
else
	flunk "no command off a terminal: usage on stderr, exit 2" "exit $rc"
fi

bad "a mistyped command gets a suggestion" "unknown command 'swep'" "did you mean 'sweep' or 'step'?" \
	-- swep presets/kroeger-ch7.yaml
bad "a cut-short command gets its completion" "did you mean 'stabilizer'?" -- stab
bad "a far-off command gets no suggestion" "unknown command 'xyzzy'" "flightstand --help" -- xyzzy
if grep -q "did you mean" "$TMP/err"; then flunk "no suggestion for xyzzy" "$(cat "$TMP/err")"; fi
bad "help of an unknown command exits 2" "unknown command 'rlocs'" "'rlocus'" -- help rlocs

# --- options: unknown, missing values, the shared parser ----------------------
P=presets/kroeger-ch7.yaml
bad "a mistyped option names it and suggests the right one" \
	"flightstand sweep: --thread: unknown option" "did you mean '--threads'?" \
	-- sweep $P --thread 2
bad "an option of another command is unknown here" "flightstand modes: --threads: unknown option" \
	-- modes $P --threads 2
bad "a missing value names the option and what it takes" \
	"flightstand run: --json: needs a value (FILE)" -- run $P --json
bad "--mode names itself and the choices" "flightstand psd: --mode: 'orbit'" \
	"stand, flight or analog" -- psd $P --channel x0 --mode orbit
bad "--threads names itself and the range" "flightstand sweep: --threads: '0'" "1 to 256" \
	-- sweep $P --param strut.k=1e5:2e5:2 --metric x0_pp --threads 0
bad "--set without = names itself" "flightstand tsti: --set: 'thrust.rise'" "PATH=VALUE" \
	-- tsti $P --set thrust.rise
bad "--json twice is refused" "flightstand run: --json: given twice" -- run $P --json a --json b
bad "an unknown --set field names --set and the path" "--set thrust.nope" "unknown field" \
	-- thrust $P --set thrust.nope=1
bad "--set on a curve file says it needs a preset" "--set thrust.peak=1" "needs a PRESET.yaml" \
	-- tsti tests/data/tsti/$(ls tests/data/tsti | grep -m1 '\.csv$') --set thrust.peak=1
bad "--set on margins without a preset names both" "--set" "needs a PRESET" \
	-- margins --num 1 --den "1 1" --set strut.k=1

# tsti and thrust take --set now.  A linear ramp to a step of rise time tau
# excites an undamped oscillator of circular frequency w to a peak of
# 1 + |sin(w tau / 2)| / (w tau / 2) (the shock spectrum of a ramp-step,
# Harris, Shock and Vibration Handbook ch. 8): at 10 Hz and tau = 0.05 s,
# w tau / 2 = pi / 2 and the TSTI is 1 + 2/pi.
run_fs tsti $P --fn 10:10:1 --set thrust.rise=0.05 --json -
got=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["points"][0]["tsti"])' "$TMP/out" 2>/dev/null)
if [ "$rc" -eq 0 ] && python3 -c 'import sys, math; g=float(sys.argv[1]); sys.exit(abs(g-(1+2/math.pi)) > 1e-6)' "${got:-nan}"; then
	pass "tsti --set thrust.rise=0.05 at 10 Hz gives 1 + 2/pi (ramp-step shock spectrum)"
else
	flunk "tsti --set thrust.rise=0.05 at 10 Hz gives 1 + 2/pi" "exit $rc, tsti $got" "$(head -c 300 "$TMP/err")"
fi
run_fs thrust $P --set thrust.peak=5600 --json -
got=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["peak"])' "$TMP/out" 2>/dev/null)
if [ "$rc" -eq 0 ] && python3 -c 'import sys; sys.exit(float(sys.argv[1]) != 5600)' "${got:-nan}"; then
	pass "thrust PRESET --set thrust.peak=5600 reports a 5600 peak"
else
	flunk "thrust PRESET --set thrust.peak=5600 reports a 5600 peak" "exit $rc, peak $got"
fi
# rlocus in its own file still shares the loop parser: --set reaches --preset.
run_fs rlocus --preset $P --set strut.k=8e5 --gains 0.5:2:3 --json -
a=$(cat "$TMP/out")
run_fs rlocus --preset $P --gains 0.5:2:3 --json -
if [ "$rc" -eq 0 ] && [ -n "$a" ] && [ "$a" != "$(cat "$TMP/out")" ]; then
	pass "rlocus --preset P --set changes the loop"
else
	flunk "rlocus --preset P --set changes the loop" "exit $rc"
fi

# --json goes through jansson with 17 significant digits: a double given on
# the command line comes back bit for bit (the old writer kept 10 digits,
# which turns 20.123456789012345 into 20.12345679).
run_fs stabilizer --omega 20.123456789012345 --mvm 5.698 --json -
if [ "$rc" -eq 0 ] && python3 -c 'import json, sys
d = json.load(open(sys.argv[1]))
sys.exit(not (d["omega"] == float("20.123456789012345") and d["mvm"] == 5.698))' "$TMP/out"; then
	pass "--json numbers round-trip exactly (omega 20.123456789012345)"
else
	flunk "--json numbers round-trip exactly" "exit $rc" "$(head -3 "$TMP/out")"
fi
# Non-finite numbers are JSON null, and the document is valid JSON: 1/(s+1)
# never reaches -180 deg, so its gain margin is infinite (MATLAB allmargin:
# GainMargin = Inf).
run_fs margins --num 1 --den "1 1" --json -
if [ "$rc" -eq 0 ] && python3 -c 'import json, sys
d = json.load(open(sys.argv[1]))
sys.exit(not (d["gm_db"] is None and d["ts"] is None and d["gain_margins"] == []))' "$TMP/out"; then
	pass "--json writes null for an infinite margin and parses"
else
	flunk "--json writes null for an infinite margin and parses" "exit $rc" "$(head -c 300 "$TMP/out")"
fi

# --- a new command costs three files plus its test (docs/hacking.md) ------------
# Each row's name appears as X(NAME) in commands.c and its cli_cmd_NAME is
# defined in exactly one file, which ui/cli/meson.build builds; no other
# file under ui/ or src/ names the command's row.
if grep -q "A new subcommand needs \*\*three files plus its test\*\*" docs/hacking.md; then
	why=""
	for c in $(cut -f1 "$TMP/list"); do
		grep -q "X($c)" ui/cli/commands.c || why="$why no X($c) in commands.c;"
		defs=$(grep -rl "^const cli_cmd cli_cmd_$c = {" ui src)
		[ "$(echo "$defs" | grep -c .)" -eq 1 ] || why="$why cli_cmd_$c defined in: $defs;"
		base=$(basename "$defs")
		[ "$base" = commands.c ] || grep -q "'$base'" ui/cli/meson.build || why="$why $base not in meson.build;"
		others=$(grep -rlw "cli_cmd_$c" ui src | grep -v -e "$defs" -e ui/cli/commands.c)
		[ -z "$others" ] || why="$why cli_cmd_$c also in $others;"
	done
	if [ -z "$why" ]; then
		pass "every command is its file, one X() row and its meson line, as docs/hacking.md says"
	else
		flunk "every command is three files" "$why"
	fi
else
	flunk "docs/hacking.md states the files a new subcommand needs"
fi

# --- the man page and the bash completion the build wrote from the table ---
if [ -n "$MAN" ]; then
	why=""
	head -3 "$MAN" | grep -q "^\.TH FLIGHTSTAND 1 \"\" \"flightstand $VERSION\"" || why="no .TH with the version"
	for c in $(cut -f1 "$TMP/list"); do
		[ -z "$why" ] && ! grep -qx ".SS \"$c\"" "$MAN" && why="no .SS for $c"
	done
	if [ -z "$why" ] && command -v groff >/dev/null; then
		groff -man -ww -z "$MAN" 2>"$TMP/groff" || why="groff failed"
		[ -s "$TMP/groff" ] && why="groff warns: $(head -2 "$TMP/groff")"
	fi
	if [ -z "$why" ]; then pass "the man page has every command of the table and groff reads it without a warning"; else flunk "the generated man page" "$why"; fi

	# complete WORDS...: what the completion offers for the last word
	complete_words() {
		bash -c 'source "$1"; shift; COMP_WORDS=("$@"); COMP_CWORD=$(($# - 1)); _flightstand; printf "%s\n" "${COMPREPLY[@]}"' \
			_ "$COMPLETION" "$@"
	}
	got=$(complete_words flightstand sw)
	if [ "$got" = sweep ]; then pass "completion: 'sw' completes to the sweep command"; else flunk "completion of 'sw'" "got: $got"; fi
	got=$(complete_words flightstand sweep P --thr)
	if [ "$got" = --threads ]; then pass "completion: sweep's --thr completes to --threads"; else flunk "completion of --thr" "got: $got"; fi
	got=$(complete_words flightstand run P --mode "" | tr '\n' ' ')
	if [ "$got" = "stand flight analog " ]; then pass "completion: --mode offers stand flight analog"; else flunk "completion of --mode" "got: $got"; fi
	got=$(complete_words flightstand run P --set strut.)
	if echo "$got" | grep -qx 'strut.k='; then pass "completion: --set offers the preset's fields (strut.k=)"; else flunk "completion of --set" "got: $got"; fi
	got=$(complete_words flightstand modes P --thr)
	if [ -z "$got" ]; then pass "completion: modes offers no option it does not take (--threads)"; else flunk "completion: modes --thr" "got: $got"; fi
fi

# --- a preset is the operand of every command that reads one ----------------------
# routh, margins, nichols, rlocus and stabilizer: PRESET gives what --preset
# PRESET gives (the alias stays), --set works with either
P7=presets/kroeger-ch7.yaml
for args in "routh" "margins" "nichols --points 50" "rlocus --gains 0.5:2:3" "stabilizer"; do
	set -- $args
	cmd=$1
	shift
	run_fs $cmd $P7 "$@" --set strut.k=7e5
	rc1=$rc
	cp "$TMP/out" "$TMP/operand"
	run_fs $cmd --preset $P7 "$@" --set strut.k=7e5
	if [ "$rc1" -eq 0 ] && [ "$rc" -eq 0 ] && [ -s "$TMP/out" ] && cmp -s "$TMP/operand" "$TMP/out"; then
		pass "$cmd PRESET is $cmd --preset PRESET"
	else
		flunk "$cmd PRESET is $cmd --preset PRESET" "exit $rc1 / $rc" "$(diff "$TMP/operand" "$TMP/out" | head -4)"
	fi
done
# the stabilizer design of the preset's damper: Figure 7-15's Omega = 20
# rad/s and M_vm = 5.698 (Chapter VII), as given by hand
run_fs stabilizer --omega 20 --mvm 5.698
cp "$TMP/out" "$TMP/byhand"
run_fs stabilizer $P7
if [ "$rc" -eq 0 ] && cmp -s "$TMP/byhand" "$TMP/out" && grep -q "Omega = 20 rad/s, M_vm = 5.698" "$TMP/out"; then
	pass "stabilizer PRESET designs for the preset's Omega and M_vm"
else
	flunk "stabilizer PRESET designs for the preset's Omega and M_vm" "exit $rc" "$(diff "$TMP/byhand" "$TMP/out" | head -4)"
fi
run_fs stabilizer $P7 --set stabilizer.omega=30
if [ "$rc" -eq 0 ] && grep -q "Omega = 30 rad/s" "$TMP/out"; then
	pass "stabilizer PRESET --set stabilizer.omega=30 designs for 30 rad/s"
else
	flunk "stabilizer PRESET --set stabilizer.omega=30 designs for 30 rad/s" "exit $rc" "$(head -3 "$TMP/out")"
fi
bad "stabilizer on a simple stabilizer's preset says the design is the damper's" \
	"stabilizer.kind is simple" -- stabilizer presets/kroeger-appb-analog.yaml
bad "stabilizer --set without a preset needs a PRESET" "--set" "needs a PRESET" \
	-- stabilizer --set stabilizer.omega=30

# live: the preset's live.backend, else sim
run_fs live presets/kroeger-ch7-live.yaml --free-run --duration 0.02
if [ "$rc" -eq 0 ] && grep -q "live on sim at" "$TMP/out"; then
	pass "live without --backend drives the sim rig"
else
	flunk "live without --backend drives the sim rig" "exit $rc" "$(head -3 "$TMP/out")" "$(cat "$TMP/err")"
fi
run_fs live presets/kroeger-ch7-live.yaml --free-run --duration 0.02 --set live.backend=replay:$TMP/no-such-log.csv
if [ "$rc" -ne 0 ] && grep -q "$TMP/no-such-log.csv" "$TMP/err"; then
	pass "live without --backend drives the preset's live.backend"
else
	flunk "live without --backend drives the preset's live.backend" "exit $rc" "$(cat "$TMP/err")"
fi

# modes --csv: one row a mode, the numbers of --json
run_fs modes $P7 --json -
cp "$TMP/out" "$TMP/modes.json"
run_fs modes $P7 --csv -
if [ "$rc" -eq 0 ] && python3 - "$TMP/modes.json" "$TMP/out" <<'PY'
import csv, json, math, sys
j = json.load(open(sys.argv[1]))
rows = list(csv.DictReader(open(sys.argv[2])))
for system, key in (("stand", "modes"), ("stand_no_stabilizer", "stand_no_stabilizer"), ("flight", "flight")):
    r = [x for x in rows if x["system"] == system]
    assert len(r) == len(j[key]) > 0, (system, len(r), len(j[key]))
    for x, m in zip(r, j[key]):
        assert float(x["freq_hz"]) == m["freq_hz"] and float(x["re"]) == m["re"], (x, m)
        assert x["kind"] == m["kind"] and int(x["multiplicity"]) == m["multiplicity"]
        z = m["zeta"]
        assert (x["zeta"] == "") == (z is None or (isinstance(z, float) and math.isnan(z))), (x, m)
        if "stabilizer_shift_hz" in m:
            assert float(x["stabilizer_shift_hz"]) == m["stabilizer_shift_hz"], (x, m)
PY
then
	pass "modes --csv -: a row per mode of the three systems, the JSON's numbers bit for bit"
else
	flunk "modes --csv -: a row per mode of the three systems, the JSON's numbers bit for bit" "exit $rc" "$(head -3 "$TMP/out")"
fi

finish
