#!/usr/bin/env bash
# test_robust.sh - docs/robustness.md's bad-input campaign, one case per reproducer:
# files are never lost (safe write: temp + checked writes + fsync + rename),
# nothing hangs (every case ends within a timeout with exit 2 or 3), sizes
# are bounded, silently wrong answers are refused or right, every file
# error names file:line:col, and one fault class gives one exit code.
#
# usage: tests/cli/test_robust.sh path/to/flightstand SOURCE_ROOT
# Prints "ok - NAME" / "not ok - NAME" per case; exits 1 if any failed.
# FS_TIMEOUT_MULT (test.sh sets it for the sanitizer build) scales the
# per-case timeouts, which only catch hangs; no case asserts a time.
. "$(dirname "$0")/lib.sh" robust "$@"
MULT=${FS_TIMEOUT_MULT:-1}
REG=tests/fuzz/regress

skip() { n=$((n + 1)); echo "ok - $1 # SKIP $2"; }
# run_fs SECONDS ARGS...: runs the binary under a timeout (times MULT),
# stdout -> $TMP/out, stderr -> $TMP/err, exit status -> $rc (124 = hung).
run_fs() {
	local t=$1
	shift
	timeout "$((t * MULT))" "$FS" "$@" >"$TMP/out" 2>"$TMP/err"
	rc=$?
}

# expect NAME CODE NEEDLE SECONDS ARGS...: exit CODE within SECONDS and
# stderr contains NEEDLE.
expect() {
	local name=$1 code=$2 needle=$3 t=$4
	shift 4
	run_fs "$t" "$@"
	if [ "$rc" -eq "$code" ] && grep -qF -- "$needle" "$TMP/err"; then
		pass "$name"
	else
		flunk "$name" "exit $rc (want $code), needle '$needle'" \
			"stderr: $(head -c 400 "$TMP/err")"
	fi
}

# A private copy of a preset whose model path is absolute.
preset_copy() { # SRC DST
	sed "s|\.\./models|$ROOT/models|" "$1" >"$2"
}
P=presets/kroeger-ch7-step.yaml

# --- 1. never lose a file ----------------------------------------------------
preset_copy $P "$TMP/self.yaml"
before=$(grep -c . "$TMP/self.yaml")
run_fs 120 tune "$TMP/self.yaml" --vary reference.e --objective x0_final_abs \
	--bounds reference.e=0.99:1.02 --set run.duration=0.2 --write "$TMP/self.yaml"
if [ "$rc" -eq 0 ] && [ -s "$TMP/self.yaml" ] &&
	"$FS" run "$TMP/self.yaml" --set run.duration=0.05 >/dev/null 2>&1 &&
	! grep -q "e: 0.998" "$TMP/self.yaml" && [ "$(ls -A "$TMP" | grep -c '^\.self')" -eq 0 ]; then
	pass "tune --write onto the preset it read: survives, loads, holds the new e (was $before lines)"
else
	flunk "tune --write onto the preset it read" "exit $rc" "$(head -c 300 "$TMP/err")" \
		"size $(wc -c <"$TMP/self.yaml")"
fi
expect "tune --write /dev/full exits 3 naming /dev/full" 3 "/dev/full: cannot write" 120 \
	tune "$TMP/self.yaml" --vary reference.e --objective x0_final_abs \
	--bounds reference.e=0.99:1.02 --set run.duration=0.2 --write /dev/full
expect "run --json /dev/full exits 3" 3 "/dev/full: cannot write" 60 \
	run $P --set run.duration=0.05 --json /dev/full
expect "run --csv /dev/full exits 3" 3 "/dev/full: cannot write" 60 \
	run $P --set run.duration=0.05 --csv /dev/full
timeout $((60 * MULT)) "$FS" run $P --set run.duration=0.05 --json - >/dev/full 2>"$TMP/err"
rc=$?
if [ "$rc" -eq 3 ] && grep -q "standard output: cannot write" "$TMP/err"; then
	pass "run --json - onto a full stdout exits 3"
else
	flunk "run --json - onto a full stdout exits 3" "exit $rc" "$(head -c 300 "$TMP/err")"
fi
expect "fit --csv /dev/full exits 3" 3 "/dev/full: cannot write" 60 \
	fit tests/data/fourier/wes_test_points.csv --terms 3 --csv /dev/full

# A full tmpfs and a read-only directory need a private mount namespace.
if [ "$(id -u)" -eq 0 ] && unshare -m true 2>/dev/null; then
	mkdir -p "$TMP/full" "$TMP/ro"
	echo '{"old": true}' >"$TMP/keep.json"
	cat >"$TMP/ns.sh" <<EOF
set -u
mount -t tmpfs -o size=64k tmpfs "$TMP/full" || exit 99
cp "$TMP/keep.json" "$TMP/full/out.csv"
timeout $((60 * MULT)) "$FS" run $P --set run.duration=1 --csv "$TMP/full/out.csv" >/dev/null 2>"$TMP/full-err"
echo \$? >"$TMP/full-rc"
cp "$TMP/full/out.csv" "$TMP/full-after"
ls -A "$TMP/full" >"$TMP/full-ls"
mount --bind "$TMP/ro" "$TMP/ro" && mount -o remount,ro,bind "$TMP/ro" || exit 98
timeout $((60 * MULT)) "$FS" run $P --set run.duration=0.05 --json "$TMP/ro/x.json" >/dev/null 2>"$TMP/ro-err"
echo \$? >"$TMP/ro-rc"
EOF
	unshare -m bash "$TMP/ns.sh"
	if [ "$(cat "$TMP/full-rc" 2>/dev/null)" = 3 ] && grep -q "out.csv: cannot write: No space left" "$TMP/full-err" &&
		cmp -s "$TMP/keep.json" "$TMP/full-after" && [ "$(cat "$TMP/full-ls")" = out.csv ]; then
		pass "--csv onto a full tmpfs exits 3, the old file intact, no temp file left"
	else
		flunk "--csv onto a full tmpfs" "rc $(cat "$TMP/full-rc" 2>/dev/null)" \
			"$(head -c 300 "$TMP/full-err" 2>/dev/null)" "left: $(cat "$TMP/full-ls" 2>/dev/null)"
	fi
	if [ "$(cat "$TMP/ro-rc" 2>/dev/null)" = 3 ] && grep -q "x.json: cannot write: Read-only file system" "$TMP/ro-err"; then
		pass "--json into a read-only directory exits 3 naming the path"
	else
		flunk "--json into a read-only directory" "rc $(cat "$TMP/ro-rc" 2>/dev/null)" \
			"$(head -c 300 "$TMP/ro-err" 2>/dev/null)"
	fi
else
	skip "--csv onto a full tmpfs" "needs root and unshare -m"
	skip "--json into a read-only directory" "needs root and unshare -m"
fi

# --- 2. never hang -----------------------------------------------------------
expect "preset '%\\xff' is refused at 1:2 (libfyaml 0.7.12 would spin)" 2 \
	"$REG/preset/pct-ff.yaml:1:2: invalid UTF-8" 5 run $REG/preset/pct-ff.yaml
expect "preset with a NUL byte is refused at its line:col" 2 \
	"$REG/preset/nul-byte.yaml:2:1: NUL byte" 5 run $REG/preset/nul-byte.yaml
expect "preset with a control byte is refused at its line:col" 2 \
	"$REG/preset/control-byte.yaml:1:7: control byte" 5 run $REG/preset/control-byte.yaml
expect "nichols --zpk with gain 1e308 ends (exit 2)" 2 "is past 1e+150" 20 \
	nichols --zpk "-1+2j -1-2j;-1 -1 -1;1e308"
expect "margins --zpk with a zero at 1e308 is refused, not scanned to inf rad/s (exit 2)" 2 \
	"zero 1 (1e+308+0j) is beyond 1e+150 rad/s" 5 margins --zpk "1e308;-1,-2;1"
Z27=";$(seq -s, -26 -1),-1e308;1"
expect "margins --zpk of 27 poles with one at -1e308 is refused before GSL's balance (exit 2)" 2 \
	"pole 27 (-1e+308+0j) is beyond 1e+150 rad/s" 5 margins --zpk "$Z27"
expect "fidelity run.duration=1e6 is refused by the memory limit, not allocated (exit 2)" 2 \
	"fidelity: the stand and flight signals need" 5 fidelity $P --set run.duration=1e6
expect "run thrust.peak=1e300 ends with exit 3 (CVODE: overflow)" 3 "overflows double" 30 \
	run $P --set thrust.peak=1e300 --set run.integrator=cvode
expect "run thrust.peak=1e300 is refused (discrete integrator: mass out of range)" 2 \
	"the motor mass leaves the range" 30 \
	run $P --set thrust.peak=1e300
expect "run.max_steps caps the whole run (1e15 link, rtol 1e-9)" 3 \
	"run.max_steps = 2000 steps in all" 30 \
	run $P --set vehicle.links.M1-M2.k=1e15 --set run.rtol=1e-9 --set run.max_steps=2000 \
	--set run.integrator=cvode
expect "run.max_wall stops a long run (1e15 link, rtol 1e-9)" 3 "run.max_wall = 0.2 s" 30 \
	run $P --set vehicle.links.M1-M2.k=1e15 --set run.rtol=1e-9 --set run.max_wall=0.2 \
	--set run.integrator=cvode
expect "run.max_wall refuses a run estimated past it (1.6e7 Hz output)" 2 \
	"over the budget run.max_wall" 10 run $P --set run.output_rate=1.6e7 --set run.max_wall=10

# --- 3. never crash on sizes -------------------------------------------------
expect "tui resize:100000x24 is refused at 1:1" 2 "resize-wide.keys:1:1: resize" 10 \
	tui presets/kroeger-ch7.yaml --keys $REG/keys/resize-wide.keys --dump "$TMP/d"
expect "tui resize:80x32768 is refused at 1:1" 2 "resize-tall.keys:1:1: resize" 10 \
	tui presets/kroeger-ch7.yaml --keys $REG/keys/resize-tall.keys --dump "$TMP/d"
expect "tui resize past int is refused" 2 "resize-overflow.keys:1:1: resize" 10 \
	tui presets/kroeger-ch7.yaml --keys $REG/keys/resize-overflow.keys --dump "$TMP/d"
expect "tui --size 5000x20 is refused" 2 "give 1 ... 1000 columns" 10 \
	tui presets/kroeger-ch7.yaml --keys $REG/keys/resize-wide.keys --size 5000x20
expect "margins --delay 1e6 is refused with the grid's size and the limit" 2 \
	"over the limit of 512 MB" 30 margins --preset $P --delay 1e6
expect "margins --delay 1000 (3 GB before) is refused" 2 "over the limit of 512 MB" 30 \
	margins --preset $P --delay 1000
expect "margins --delay 1e308 is refused (lag phase past double)" 2 "double precision keeps" 30 \
	margins --preset $P --delay 1e308

# --- 4. memory bounded -------------------------------------------------------
ln -s /dev/zero "$TMP/zero.csv"
expect "/dev/zero as a thrust file is refused at 1:1" 2 "zero.csv:1:1: NUL byte" 10 \
	thrust "$TMP/zero.csv"
expect "/dev/zero as a points file is refused at 1:1" 2 "/dev/zero:1:1: NUL byte" 10 \
	fit /dev/zero --terms 2
expect "/dev/zero as a preset is refused with the size cap" 2 "larger than" 10 run /dev/zero
python3 -c "print('0,' + '1' * 100000)" >"$TMP/long.csv"
expect "a 100 kB line is refused at its column" 2 "long.csv:1:65537: line longer than 65536" 10 \
	thrust "$TMP/long.csv"
expect "run output memory counts the channels (1.6e7 Hz x 3 s x 14 ch, a trace for --csv)" 2 \
	"48000001 samples x 14 channels x 8 bytes), over the limit of 1e+03 MB" 10 \
	run $P --set run.output_rate=1.6e7 --set run.max_memory=1000 --csv "$TMP/never.csv"
expect "a summary-only run counts the x0 column it keeps (1.6e7 Hz x 3 s)" 2 \
	"run: the output needs 384 MB (48000001 samples of x0 x 8 bytes, for the summary), over the limit of 100 MB" 10 \
	run $P --set run.output_rate=1.6e7 --set run.max_memory=100
# (1e7 points: at a few ms a firing, the estimate is hours on any machine;
# 1e6 was 1500 s on a fast one, under the limit, and the sweep then ran)
expect "a 1e7-point sweep is refused with its time estimate" 2 "over the limit of 3600 s" 120 \
	sweep $P --param reference.e=0.99:1.01:10000 --param reference.f=0.9:1:1000 --metric x0_pp
expect "--max-time is the sweep's override" 2 "over the limit of 0.001 s" 120 \
	sweep $P --param reference.e=0.99:1.01:10 --metric x0_pp --max-time 0.001

# --- 5. never silently wrong -------------------------------------------------
expect "stabilizer --omega 1e308 is refused, not inf/nan" 2 "outside double precision" 10 \
	stabilizer --omega 1e308
run_fs 30 margins --num 1 --den "1 3 3 1" --gain 1e100
if [ "$rc" -eq 0 ] && grep -q "1.732051" "$TMP/out"; then
	pass "margins K/(s+1)^3, K = 1e100: the crossing at sqrt(3) = 1.732 rad/s is found"
else
	flunk "margins K = 1e100 finds 1.732 rad/s" "exit $rc" "$(head -c 300 "$TMP/out")"
fi
expect "margins --gain 1e200 is refused instead of missing 1.732 rad/s" 2 "is past 1e+150" 30 \
	margins --num 1 --den "1 3 3 1" --gain 1e200
run_fs 10 thrust --check $REG/thrust/burn-inf.csv
if [ "$rc" -eq 1 ] && grep -q "burn-inf.csv:4:1: .*the curve's span or impulse overflows" "$TMP/out"; then
	pass "thrust --check fails a curve whose burn time is inf, naming line 4"
else
	flunk "thrust --check fails burn time inf" "exit $rc" "$(head -c 300 "$TMP/out")"
fi
expect "a thrust table whose impulse is inf is refused" 2 "burn-inf.csv:4:1:" 10 \
	thrust $REG/thrust/burn-inf.csv
# Routh: s^64 + 1 has its 64 roots on the unit circle at odd multiples of
# pi/64, 32 with Re > 0 (de Moivre); the double-precision array says 22.
s64="1$(printf ' 0%.0s' $(seq 63)) 1"
run_fs 30 routh --poly "$s64" --json -
if [ "$rc" -eq 3 ] && python3 -c "
import json, sys
d = json.load(open('$TMP/out'))
sys.exit(0 if d['rhp'] == 32 and d['array_reliable'] is False else 1)" &&
	grep -q "no trustworthy count" "$TMP/err"; then
	pass "routh s^64+1: rhp 32 (the roots'), array marked unreliable, exit 3"
else
	flunk "routh s^64+1" "exit $rc" "$(head -c 300 "$TMP/err")"
fi
p512=$(python3 -c "from math import comb; print(' '.join(repr(float(comb(512, k))) for k in range(513)))")
expect "routh (s+1)^512: exit 3, no trustworthy count claimed" 3 "no trustworthy count" 60 \
	routh --poly "$p512"
expect "modes with a 1e15 link refuses to call real modes rigid" 2 "cannot be told from a rigid mode" 30 \
	modes $P --set vehicle.links.M1-M2.k=1e15

# --- 6. errors that point at the place --------------------------------------
cat >"$TMP/noattach.yaml" <<EOF
model: $ROOT/models/kroeger-ch7.yaml
thrust: {shape: step, peak: 100}
stabilizer: {kind: damper, omega: 20}
EOF
expect "missing stabilizer.attach names file:line:col" 2 "noattach.yaml:3:14: stabilizer.attach" 10 \
	run "$TMP/noattach.yaml"
cat >"$TMP/burn.yaml" <<EOF
model: $ROOT/models/kroeger-ch7.yaml
thrust:
  shape: trapezoid
  peak: 2800
  rise: 0.5
  fall: 0.5
  burn_time: 0.3
stabilizer: {attach: M2}
EOF
expect "burn_time < rise + fall names file:line:col" 2 "burn.yaml:7:14: thrust.burn_time" 10 \
	run "$TMP/burn.yaml"
sed 's/^\(\s*link: *{k: *\)[0-9.e]*/\19e9/' models/kroeger-ch7.yaml >"$TMP/stiff-model.yaml"
sed "s|$ROOT/models/kroeger-ch7.yaml|$TMP/stiff-model.yaml|; s/burn_time: 0.3/burn_time: 3/" \
	"$TMP/burn.yaml" >"$TMP/stiff.yaml"
expect "motor.link.k >= K_om names the model file's line:col" 2 "stiff-model.yaml:26:13: motor.link.k" 10 \
	run "$TMP/stiff.yaml"
sed 's/burn_time: 0.3/burn_time: 3/' "$TMP/burn.yaml" >"$TMP/mass.yaml"
run_fs 10 run "$TMP/mass.yaml" --set motor.burn_rate=10
if [ "$rc" -eq 2 ] && grep -q "^flightstand: --set motor.burn_rate=...: motor mass would reach" "$TMP/err" &&
	! grep -q "nan" "$TMP/err"; then
	pass "a motor mass that would go negative names the --set that did it, no nan"
else
	flunk "negative motor mass names --set" "exit $rc" "$(head -c 300 "$TMP/err")"
fi
# every fixture error in tests/preset and every bad_* file in tests/data
loc='^flightstand: [^ ]+:[0-9]+:[0-9]+: '
bad=""
for f in tests/preset/*.yaml; do
	case $f in */good-*|*/split-vehicle*|*/ch7-short.yaml) continue ;; esac  # valid presets (cli-files)
	"$FS" run "$f" >/dev/null 2>"$TMP/e"
	r=$?
	{ [ "$r" -eq 2 ] && grep -Eq "$loc" "$TMP/e"; } || bad="$bad $f($r: $(head -c 120 "$TMP/e"))"
done
for f in tests/data/thrust/bad_* tests/data/fourier/bad_*; do
	case $f in *fourier*) args=(fit "$f" --terms 1) ;; *) args=(thrust "$f") ;; esac
	"$FS" "${args[@]}" >/dev/null 2>"$TMP/e"
	r=$?
	{ [ "$r" -eq 2 ] && grep -Eq "$loc" "$TMP/e"; } || bad="$bad $f($r: $(head -c 120 "$TMP/e"))"
done
for f in $REG/preset/* $REG/thrust/* $REG/points/*; do
	case $f in */preset/*) args=(run "$f") ;; */points/*) args=(fit "$f" --terms 1) ;; *) args=(thrust "$f") ;; esac
	"$FS" "${args[@]}" >/dev/null 2>"$TMP/e"
	r=$?
	{ [ "$r" -eq 2 ] && grep -Eq "$loc" "$TMP/e"; } || bad="$bad $f($r: $(head -c 120 "$TMP/e"))"
done
if [ -z "$bad" ]; then
	pass "every file error in tests/preset, tests/data and the regression inputs: exit 2 with file:line:col"
else
	flunk "every file error carries file:line:col" "$bad"
fi
# one exit code per fault class: a file that cannot be opened is bad input
bad=""
for c in "run" "thrust" "fit --terms 1" "tsti" "thrust --check"; do
	# shellcheck disable=SC2086
	"$FS" ${c%% *} "$TMP/no-such-file.csv" ${c#* } >/dev/null 2>"$TMP/e" </dev/null
	r=$?
	[ "$c" = run ] && { "$FS" run "$TMP/no-such.yaml" >/dev/null 2>"$TMP/e"; r=$?; }
	[ "$r" -eq 2 ] || bad="$bad [$c: $r]"
done
[ -z "$bad" ] && pass "a missing file is exit 2 from run, thrust, thrust --check, fit and tsti" ||
	flunk "a missing file is exit 2 everywhere" "$bad"
ln -s /etc/passwd "$TMP/passwd.csv"
cat >"$TMP/foreign.yaml" <<EOF
model: $ROOT/models/kroeger-ch7.yaml
thrust: {shape: table, file: $TMP/passwd.csv}
stabilizer: {attach: M2}
EOF
run_fs 10 run "$TMP/foreign.yaml"
if [ "$rc" -eq 2 ] && grep -q "passwd.csv:[0-9]*:[0-9]*:" "$TMP/err" && ! grep -q "root\|daemon\|nologin" "$TMP/err"; then
	pass "a table file the preset names is never echoed (/etc/passwd), only its place"
else
	flunk "foreign file not echoed" "exit $rc" "$(head -c 300 "$TMP/err")"
fi

finish
