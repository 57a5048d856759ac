#!/usr/bin/env bash
# test_mc.sh - `flightstand mc`, `tune --robust` and MPI runs of mc and
# sweep, driven as a user would: exit codes, one-line errors naming
# file:line:col, bit-identical JSON and CSV for 1, 2, 3 threads and for
# mpirun -n 1, 2, 3 (--oversubscribe), Ctrl-C keeping the finished samples,
# and a robust balance that beats the nominal one on an independent set.
#
# usage: tests/cli/test_mc.sh path/to/flightstand SOURCE_ROOT
# Prints "ok - NAME" / "not ok - NAME" per case; exits 1 if any failed.
. "$(dirname "$0")/lib.sh" mc "$@"

# bad_mc NAME FIXTURE NEEDLE...: `mc FIXTURE` exits 2 with one stderr line
# naming the fixture and containing every needle.
bad_mc() {
	local name=$1 file=$2
	shift 2
	run_fs mc "$file"
	local why=""
	[ "$rc" -eq 2 ] || why="exit $rc, expected 2"
	[ -z "$why" ] && [ "$(wc -l <"$TMP/err")" -ne 1 ] && why="stderr is not one line"
	for needle in "$file:" "$@"; do
		[ -z "$why" ] && ! grep -qF -- "$needle" "$TMP/err" && why="stderr lacks '$needle'"
	done
	if [ -z "$why" ]; then pass "$name"; else flunk "$name" "$why" "stderr: $(head -c 400 "$TMP/err")"; fi
}

D=tests/data/mc
bad_mc "mc: an unknown field names uncertainty.params[0].path at 7:14" \
	$D/bad-path.yaml "$D/bad-path.yaml:7:14:" "uncertainty.params[0].path" "motor.mas"
bad_mc "mc: a normal without sigma or tol says what it needs" \
	$D/bad-dist.yaml "$D/bad-dist.yaml:8:" "needs sigma or tol"
bad_mc "mc: a correlation of 1.5 is refused at its rho" \
	$D/bad-corr.yaml "$D/bad-corr.yaml:10:42:" "rho" "between -1 and 1"
bad_mc "mc: a lognormal around zero is refused naming its line" \
	$D/bad-lognormal.yaml "$D/bad-lognormal.yaml:7:14:" "positive centre"
bad_mc "mc: a preset without uncertainty: says so" presets/kroeger-ch7-step.yaml \
	"uncertainty"
run_fs mc presets/kroeger-ch7-tolerance.yaml --samples 0
if [ "$rc" -eq 2 ] && grep -q -- "--samples" "$TMP/err"; then pass "mc: --samples 0 exits 2"
else flunk "mc: --samples 0 exits 2" "exit $rc: $(cat "$TMP/err")"; fi

# ---------------------------------------------------------------- threads
P=presets/kroeger-ch7-tolerance.yaml
ok=1
for t in 1 2 3; do
	run_fs mc $P --samples 9 --threads $t --json "$TMP/t$t.json" --csv "$TMP/t$t.csv"
	[ "$rc" -eq 0 ] || { ok=0; flunk "mc: --threads $t runs" "exit $rc: $(head -c 300 "$TMP/err")"; }
done
if [ $ok -eq 1 ] && cmp -s "$TMP/t1.json" "$TMP/t2.json" && cmp -s "$TMP/t1.json" "$TMP/t3.json" &&
	cmp -s "$TMP/t1.csv" "$TMP/t2.csv" && cmp -s "$TMP/t1.csv" "$TMP/t3.csv"; then
	pass "mc: JSON and CSV bit-identical for 1, 2 and 3 threads"
else
	flunk "mc: JSON and CSV bit-identical for 1, 2 and 3 threads" "$(diff "$TMP/t1.json" "$TMP/t2.json" | head -5)"
fi

# The CSV: a header of sample, the 8 parameters and the metrics, one row per
# sample, every uniform bias within its +-10 lbf, every value finite.
if python3 - "$TMP/t1.csv" <<'PY'
import csv, math, sys
rows = list(csv.reader(open(sys.argv[1])))
h = rows[0]
assert h[0] == "sample" and h[1] == "sensors.mass_error" and "x0_final_abs" in h, h
assert len(h) == 1 + 8 + 4, h          # the checks add no metric: listed already
assert len(rows) == 10, len(rows)
b = h.index("sensors.force_bias")
for r in rows[1:]:
    assert all(math.isfinite(float(v)) for v in r), r
    assert -10 <= float(r[b]) <= 10, r[b]
assert [int(r[0]) for r in rows[1:]] == list(range(9))
PY
then pass "mc: CSV has every sample's parameters and metrics"
else flunk "mc: CSV has every sample's parameters and metrics" "$(head -3 "$TMP/t1.csv")"; fi

# The JSON: statistics, both intervals per check, a ranking per metric.
if python3 - "$TMP/t1.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
assert d["samples"] == 9 and d["finished"] == 9 and d["scheme"] == "lhs"
m = {x["name"]: x for x in d["metrics"]}
q = m["x0_pp"]["quantiles"]
assert q["p05"] <= q["p50"] <= q["p95"] <= q["p99"]
assert len(m["x0_final_abs"]["influence"]) == 8
for c in d["checks"]:
    lo, hi = c["wilson_95"]
    assert 0 <= lo <= c["p_fail"] <= hi <= 1, c
assert "any_check" in d
PY
then pass "mc: JSON has quantiles, Wilson and Clopper-Pearson intervals, rankings"
else flunk "mc: JSON has quantiles, Wilson and Clopper-Pearson intervals, rankings" "$(head -c 300 "$TMP/t1.json")"; fi

# ------------------------------------------------------------------ the gate
# --max-pfail gates on the upper end of the 95 % Wilson score interval of
# P(fail) (Wilson 1927: (p + z^2/2n -+ z sqrt(p(1-p)/n + z^2/4n^2)) /
# (1 + z^2/n), z = 1.959964), recomputed here from the counts printed.
T=presets/kroeger-ch7-tolerance.yaml
gate_case() { # NAME EXPECTED_RC ARGS...
	local name=$1 want=$2
	shift 2
	run_fs mc $T --samples 100 "$@"
	local why=""
	[ "$rc" -eq "$want" ] || why="exit $rc, expected $want"
	[ -z "$why" ] && ! grep -q "^gate: " "$TMP/out" && why="no gate line"
	if [ -z "$why" ]; then pass "$name"; else flunk "$name" "$why" "$(tail -3 "$TMP/out")" "$(cat "$TMP/err")"; fi
}
gate_case "mc --max-pfail 0.25: the Wilson interval lies below it, exit 0" 0 --max-pfail 0.25
gate_case "mc --max-pfail 0.15: P(fail) below it but the interval's upper end above, exit 1" 1 --max-pfail 0.15
gate_case "mc --max-pfail 0.05: the Wilson interval lies above it, exit 1" 1 --max-pfail 0.05
if python3 - "$TMP/out" <<'PY'
import math, re, sys
t = open(sys.argv[1]).read()
m = re.search(r"^gate: P\(fail\) ([0-9.]+) \(([0-9]+)/([0-9]+)\), Wilson 95 % \[([0-9.]+), ([0-9.]+)\]: upper > --max-pfail 0.05: FAILED$", t, re.M)
assert m, t[-400:]
k, n = int(m.group(2)), int(m.group(3))
z = 1.959963984540054
p = k / n
c = (p + z * z / (2 * n)) / (1 + z * z / n)
h = z / (1 + z * z / n) * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
assert abs(float(m.group(4)) - (c - h)) < 6e-5 and abs(float(m.group(5)) - (c + h)) < 6e-5, (c - h, c + h, m.groups())
assert float(m.group(4)) > 0.05
# the gate counts as "any check" does (no check of this preset is expect: fail)
a = re.search(r"^  any check +[0-9.]+  ([0-9]+)/([0-9]+)", t, re.M)
assert a and (int(a.group(1)), int(a.group(2))) == (k, n), a
PY
then
	pass "mc gate: the interval printed is the Wilson interval of the counts, above 0.05"
else
	flunk "mc gate: the interval printed is the Wilson interval of the counts, above 0.05"
fi
gate_case "mc --min-margin 0: a sample outside a limit, exit 1" 1 --min-margin 0
gate_case "mc --min-margin -0.5: every sample within half a limit of it, exit 0" 0 --min-margin -0.5
run_fs mc $T --samples 100 --max-pfail 0.25 --json -
if [ "$rc" -eq 0 ] && python3 -c '
import json, sys
g = json.load(open(sys.argv[1]))["gate"]
assert g["passed"] and g["max_pfail"] == 0.25 and g["wilson_95"][1] < 0.25, g
' "$TMP/out"; then
	pass "mc --max-pfail --json -: the gate with its interval in the JSON"
else
	flunk "mc --max-pfail --json -: the gate with its interval in the JSON" "exit $rc" "$(head -c 300 "$TMP/out")"
fi
run_fs mc $T --max-pfail 1.5
if [ "$rc" -eq 2 ] && grep -q -- "--max-pfail: a probability from 0 to 1" "$TMP/err"; then
	pass "mc --max-pfail 1.5 exits 2"
else
	flunk "mc --max-pfail 1.5 exits 2" "exit $rc" "$(cat "$TMP/err")"
fi
sed -e '/^checks:/d' -e '/^  - {metric/d' -e "s#\.\./models/#$ROOT/models/#" $T >"$TMP/nochecks.yaml"
run_fs mc "$TMP/nochecks.yaml" --max-pfail 0.1
if [ "$rc" -eq 2 ] && grep -q "no checks to gate on" "$TMP/err"; then
	pass "mc --max-pfail on a preset without checks exits 2"
else
	flunk "mc --max-pfail on a preset without checks exits 2" "exit $rc" "$(cat "$TMP/err")"
fi

# -------------------------------------------------------------------- MPI
# CI runs as root; Open MPI refuses that unless told.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_rmaps_base_oversubscribe=1
# Under the sanitizer build: Open MPI's own allocations (from its dlclosed
# components) are suppressed; full unwinding lets LSan see they are its.
SUPP=$(pwd)/tests/cli/lsan-mpi.supp
mpirun_fs() {
	ASAN_OPTIONS="${ASAN_OPTIONS:-}:fast_unwind_on_malloc=0" \
		LSAN_OPTIONS="${LSAN_OPTIONS:-}:suppressions=$SUPP" mpirun "$@"
}
if command -v mpirun >/dev/null; then
	ok=1
	for np in 1 2 3; do
		mpirun_fs -n $np --oversubscribe "$FS" mc $P --samples 9 --json "$TMP/m$np.json" \
			--csv "$TMP/m$np.csv" >"$TMP/m$np.out" 2>"$TMP/m$np.err"
		rc=$?
		if [ "$rc" -ne 0 ]; then ok=0; flunk "mpirun -n $np mc runs" "exit $rc: $(head -c 300 "$TMP/m$np.err")"; fi
		# one report: rank 0 alone writes (a binary without MPI would
		# print one per process)
		reports=$(grep -c '^mc ' "$TMP/m$np.out")
		if [ "$reports" -ne 1 ]; then ok=0; flunk "mpirun -n $np mc: rank 0 alone reports" "$reports reports"; fi
		cmp -s "$TMP/m$np.json" "$TMP/t2.json" && cmp -s "$TMP/m$np.csv" "$TMP/t2.csv" || {
			ok=0; flunk "mpirun -n $np mc: the same bytes as 2 threads" "$(diff "$TMP/m$np.json" "$TMP/t2.json" | head -5)"; }
	done
	[ $ok -eq 1 ] && pass "mc: mpirun -n 1, 2, 3 write the JSON and CSV of the threaded run, bit for bit"

	# sweep across ranks, one of its points failing (motor.mass -1)
	S="presets/kroeger-ch7-step.yaml --param motor.mass=0.5,0.518,-1,0.53,0.54 --metric x0_pp,x0_final"
	run_fs sweep $S --threads 2 --json "$TMP/s0.json" --csv "$TMP/s0.csv"
	ok=1
	grep -q '"error"' "$TMP/s0.json" || { ok=0; flunk "sweep: the failing point carries its error" "$(head -c 300 "$TMP/s0.json")"; }
	for np in 2 3; do
		mpirun_fs -n $np --oversubscribe "$FS" sweep $S --json "$TMP/s$np.json" \
			--csv "$TMP/s$np.csv" >"$TMP/s$np.out" 2>&1
		cmp -s "$TMP/s$np.json" "$TMP/s0.json" && cmp -s "$TMP/s$np.csv" "$TMP/s0.csv" || {
			ok=0; flunk "mpirun -n $np sweep: the same bytes as threads" "$(diff "$TMP/s$np.json" "$TMP/s0.json" | head -5)"; }
	done
	[ $ok -eq 1 ] && pass "sweep: mpirun -n 2, 3 write the threaded JSON and CSV, a failed point's error included"
else
	flunk "mpirun is on PATH (scripts/setup.sh installs openmpi-bin)" "install openmpi-bin libopenmpi-dev"
fi

# ----------------------------------------------------------------- Ctrl-C
"$FS" mc $P --samples 3000 --threads 2 --json "$TMP/c.json" --csv "$TMP/c.csv" \
	>"$TMP/c.out" 2>"$TMP/c.err" &
pid=$!
sleep 2
kill -INT $pid
wait $pid
rc=$?
if [ "$rc" -eq 130 ] && python3 - "$TMP/c.json" "$TMP/c.csv" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
rows = open(sys.argv[2]).read().splitlines()
assert 0 < d["finished"] < 3000, d["finished"]
assert len(rows) == d["finished"] + 1, (len(rows), d["finished"])
assert all(m["samples"] == d["finished"] for m in d["metrics"])
PY
then pass "mc: Ctrl-C exits 130 and writes the samples that finished"
else flunk "mc: Ctrl-C exits 130 and writes the samples that finished" "exit $rc: $(tail -c 300 "$TMP/c.err")"; fi

# ---------------------------------------------------------- tune --robust
# Must show 5: with the load-cell bias uncertain (uniform 0..150 lbf, the
# motor firing 0.5 s after power-on), the e minimising the 95th percentile
# of x0_pp over 16 Latin-hypercube samples differs from the nominal
# optimum, and on an independent set (200 random samples, seed 7) its 95th
# percentile is the lower.
B=$D/ch7-step-bias.yaml
run_fs tune $B --vary reference.e --bounds reference.e=0.998:1.008 --objective x0_pp \
	--robust q95 --samples 16 --threads 2 --json "$TMP/r.json"
if [ "$rc" -eq 0 ] && python3 - "$TMP/r.json" >"$TMP/e.txt" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
en = d["nominal"]["optimum"]["reference.e"]
er = d["robust"]["optimum"]["reference.e"]
assert abs(er - en) > 1e-5, (en, er)
assert d["robust"]["statistic_value"] < d["nominal"]["statistic_value"]
assert d["optimum"]["reference.e"] == er
print(repr(en), repr(er))
PY
then
	read -r en er <"$TMP/e.txt"
	"$FS" mc $B --set reference.e=$en --samples 200 --scheme random --seed 7 --threads 2 --json "$TMP/qn.json" >/dev/null 2>&1
	"$FS" mc $B --set reference.e=$er --samples 200 --scheme random --seed 7 --threads 2 --json "$TMP/qr.json" >/dev/null 2>&1
	if python3 - "$TMP/qn.json" "$TMP/qr.json" <<'PY'
import json, sys
q = [next(m for m in json.load(open(f))["metrics"] if m["name"] == "x0_pp")["quantiles"]["p95"] for f in sys.argv[1:]]
assert q[1] < q[0], q
PY
	then pass "tune --robust: e differs from the nominal optimum and has the lower p95 on an independent set"
	else flunk "tune --robust: lower p95 on an independent set" "$(cat "$TMP/e.txt")"; fi
else
	flunk "tune --robust: e differs from the nominal optimum" "exit $rc: $(head -c 300 "$TMP/err") $(cat "$TMP/e.txt" 2>/dev/null)"
fi
run_fs tune $B --vary sensors.force_bias --bounds sensors.force_bias=0:10 --objective x0_pp --robust q95
if [ "$rc" -eq 2 ] && grep -q "also uncertain" "$TMP/err"; then pass "tune --robust: an uncertain field cannot be tuned"
else flunk "tune --robust: an uncertain field cannot be tuned" "exit $rc: $(cat "$TMP/err")"; fi

# ---------------------------------------------------------------- the TUI
# The Sweep screen's Monte Carlo mode: the golden screen (FS_TUI_UPDATE_GOLDEN=1
# rewrites it), and its failure count equal to the CLI's for the same study.
G=tests/tui/mc
LC_ALL=C.UTF-8 "$FS" tui $P --size 100x30 --keys $G/mc.keys --dump "$TMP/mc.txt" 2>"$TMP/tui.err"
rc=$?
if [ "${FS_TUI_UPDATE_GOLDEN:-0}" = 1 ] && [ "$rc" -eq 0 ]; then cp "$TMP/mc.txt" $G/mc.txt; fi
if [ "$rc" -eq 0 ] && diff -u $G/mc.txt "$TMP/mc.txt" >"$TMP/mc.diff"; then
	pass "tui: the Sweep screen's Monte Carlo mode matches its golden screen"
else
	flunk "tui: the Sweep screen's Monte Carlo mode matches its golden screen" "exit $rc" "$(head -20 "$TMP/mc.diff")"
fi
run_fs mc $P --samples 40 --json "$TMP/tui-cli.json"
tui_fails=$(sed -n 's/.*any check .* \([0-9]*\)\/40.*/\1/p' "$TMP/mc.txt")
cli_fails=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["any_check"]["fails"])' "$TMP/tui-cli.json")
if [ -n "$tui_fails" ] && [ "$tui_fails" = "$cli_fails" ]; then
	pass "tui: the Monte Carlo mode's P(fail) is the CLI's ($cli_fails/40)"
else
	flunk "tui: the Monte Carlo mode's P(fail) is the CLI's" "tui '$tui_fails', cli '$cli_fails'"
fi

finish
