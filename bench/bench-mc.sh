#!/usr/bin/env bash
# bench-mc.sh - the speed figures of docs/uncertainty.md: N Chapter VII firings (3 s
# each, presets/kroeger-ch7-tolerance.yaml) as a Monte Carlo study on 2
# cores: wall time, CPU time, firings per second per core (by wall time on
# 2 cores, and per CPU-second, which a loaded machine does not distort);
# then the same study under `mpirun -n 2` (one thread a rank) against 2
# threads, and whether the two wrote the same bytes.  A benchmark, not a
# test:
#   bench/bench-mc.sh [build/ui/cli/flightstand] [N]
set -u
FS=${1:-build/ui/cli/flightstand}
N=${2:-10000}
P=presets/kroeger-ch7-tolerance.yaml
TMP=$(mktemp -d "${TMPDIR:-/tmp}/fs-bench-mc.XXXXXX")
trap 'rm -rf "$TMP"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1

# measure LABEL COMMAND...: wall and CPU (user + system of the children)
measure() {
	local label=$1
	shift
	python3 - "$label" "$N" "$@" <<'PY'
import resource, subprocess, sys, time
label, n, cmd = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
t = time.time()
rc = subprocess.run(cmd, stdout=subprocess.DEVNULL).returncode
wall = time.time() - t
r = resource.getrusage(resource.RUSAGE_CHILDREN)
cpu = r.ru_utime + r.ru_stime
print(f"{label:<28} {n} firings: wall {wall:7.1f} s ({n / wall / 2:6.1f} firings/s/core "
      f"on 2 cores), CPU {cpu:7.1f} s ({n / cpu:6.1f} firings per CPU-second){'' if rc == 0 else f'  EXIT {rc}'}")
PY
}

echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg); $(nproc) cores"
measure "2 threads" "$FS" mc $P --samples "$N" --threads 2 --json "$TMP/t.json" --csv "$TMP/t.csv"
if command -v mpirun >/dev/null; then
	measure "mpirun -n 2 (1 thread each)" mpirun -n 2 "$FS" mc $P --samples "$N" \
		--threads 1 --json "$TMP/m.json" --csv "$TMP/m.csv"
	if cmp -s "$TMP/t.json" "$TMP/m.json" && cmp -s "$TMP/t.csv" "$TMP/m.csv"; then
		echo "mpirun -n 2 wrote the same JSON and CSV as 2 threads"
	else
		echo "mpirun -n 2 output DIFFERS from 2 threads"
	fi
fi
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
