#!/usr/bin/env bash
# test_modules.sh - PLplot and MPI are modules (ui/module/module.h) that
# the binary loads only when it draws or runs under an MPI launcher: a
# run, a check and --version map neither library (the dynamic loader's
# own record, LD_DEBUG=libs), --plot loads fs-plot.so, and a binary whose
# module is missing says so in one line, exits 3 and writes nothing.
#
# usage: tests/cli/test_modules.sh path/to/flightstand SOURCE_ROOT
. "$(dirname "$0")/lib.sh" modules "$@"

# libs_of ARGS...: the shared objects the dynamic loader opened for one
# flightstand run, one per line
libs_of() {
	LD_DEBUG=libs "$FS" "$@" 2>&1 >/dev/null </dev/null |
		sed -n 's/.*calling init: \(.*\)$/\1/p'
}

libs=$(libs_of run presets/kroeger-ch7.yaml)
if [ -n "$libs" ] && ! grep -q 'plplot\|libmpi\|fs-plot\|fs-mpi\|cairo' <<<"$libs"; then
	pass "run maps neither PLplot, cairo nor Open MPI ($(wc -l <<<"$libs") objects)"
else
	flunk "run maps neither PLplot nor MPI" "$(grep 'plplot\|mpi\|cairo' <<<"$libs" | head -3)"
fi
libs=$(libs_of --version)
if [ -n "$libs" ] && ! grep -q 'plplot\|libmpi' <<<"$libs"; then
	pass "--version maps neither PLplot nor Open MPI"
else
	flunk "--version maps neither PLplot nor MPI" "$libs"
fi
libs=$(libs_of run presets/kroeger-ch7.yaml --plot "$TMP/a.svg")
if grep -q 'fs-plot.so' <<<"$libs" && grep -q 'libplplot' <<<"$libs" &&
   ! grep -q 'libmpi' <<<"$libs" && head -c 5 "$TMP/a.svg" | grep -q '<?xml'; then
	pass "--plot loads fs-plot.so and PLplot, and draws"
else
	flunk "--plot loads fs-plot.so" "$(head -c 200 "$TMP/a.svg" 2>&1)" "$libs"
fi

# a copy of the binary alone, away from its modules (the install
# directory does not hold them in a build tree)
mkdir "$TMP/bin"
cp "$FS" "$TMP/bin/flightstand"
lone=$TMP/bin/flightstand
"$lone" run presets/kroeger-ch7.yaml --plot "$TMP/b.svg" >"$TMP/out" 2>"$TMP/err" </dev/null
rc=$?
if [ "$rc" -eq 3 ] && [ "$(wc -l <"$TMP/err")" -eq 1 ] &&
   grep -q "b.svg: cannot write the plot: cannot load the module fs-plot.so (looked in .*$TMP/bin" "$TMP/err" &&
   [ ! -e "$TMP/b.svg" ] && grep -q 'x0 peak to peak' "$TMP/out"; then
	pass "a missing fs-plot.so: one line naming the file and where it looked, exit 3, no file"
else
	flunk "a missing fs-plot.so" "exit $rc" "$(cat "$TMP/err")"
fi
FLIGHTSTAND_MODULE_DIR=$(dirname "$FS") "$lone" run presets/kroeger-ch7.yaml \
	--plot "$TMP/c.svg" >/dev/null 2>"$TMP/err" </dev/null
rc=$?
if [ "$rc" -eq 0 ] && head -c 5 "$TMP/c.svg" | grep -q '<?xml'; then
	pass "FLIGHTSTAND_MODULE_DIR points a lone binary at its modules"
else
	flunk "FLIGHTSTAND_MODULE_DIR" "exit $rc" "$(cat "$TMP/err")"
fi
# a module from another build (another interface version): refused
# before it is called, in one line, exit 3
if command -v cc >/dev/null; then
	mkdir "$TMP/old"
	cat >"$TMP/old/old.c" <<'EOF'
typedef struct { unsigned abi, size_a, size_b; } tag;
const tag fs_module_interface = {999, 1, 2};
int fs_plot_render(void) { return 0; }
EOF
	cc -shared -fPIC -o "$TMP/old/fs-plot.so" "$TMP/old/old.c"
	FLIGHTSTAND_MODULE_DIR=$TMP/old "$lone" run presets/kroeger-ch7.yaml --plot "$TMP/d.svg" \
		>/dev/null 2>"$TMP/err" </dev/null
	rc=$?
	if [ "$rc" -eq 3 ] && [ "$(wc -l <"$TMP/err")" -eq 1 ] && [ ! -e "$TMP/d.svg" ] &&
	   grep -q "fs-plot.so is from another build (interface 999, sizes 1/2; this binary's [0-9]*, " "$TMP/err"; then
		pass "a fs-plot.so from another build is refused, not called: one line, exit 3"
	else
		flunk "a fs-plot.so from another build is refused" "exit $rc" "$(cat "$TMP/err")"
	fi
else
	pass "a module from another build: skipped: no C compiler"
fi

# started as rank 0 of 2 by a PMI launcher, with no fs-mpi.so to load:
# refused, rather than two ranks each doing all the work
PMI_RANK=0 PMI_SIZE=2 "$lone" mc presets/kroeger-ch7-tolerance.yaml --samples 4 \
	>"$TMP/out" 2>"$TMP/err" </dev/null
rc=$?
if [ "$rc" -eq 3 ] && grep -q 'started by an MPI launcher as one of 2 ranks, but cannot load the module fs-mpi.so' "$TMP/err" &&
   [ "$(wc -l <"$TMP/err")" -eq 1 ]; then
	pass "two ranks under a launcher without fs-mpi.so: one line, exit 3"
else
	flunk "two ranks under a launcher without fs-mpi.so" "exit $rc" "$(cat "$TMP/err")"
fi
# one rank, or PMIx without a size (Slurm's srun -n1 with pmix): a warning,
# and the run goes on alone
PMIX_RANK=0 "$lone" mc presets/kroeger-ch7-tolerance.yaml --samples 4 \
	>"$TMP/out" 2>"$TMP/err" </dev/null
rc=$?
if [ "$rc" -eq 0 ] && grep -q 'running as one process' "$TMP/err" && [ -s "$TMP/out" ]; then
	pass "PMIx without a world size and no fs-mpi.so: a warning, then one process"
else
	flunk "PMIx without a world size runs alone" "exit $rc" "$(cat "$TMP/err")"
fi

finish
