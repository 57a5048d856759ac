# Benchmarks: built, not run by the test suite.
executable('bench-run', 'bench_run.c', dependencies : [flightstand_dep])
executable('bench-analysis', 'bench_analysis.c', dependencies : [flightstand_dep])
executable('bench-fidelity', 'bench_fidelity.c', dependencies : [flightstand_dep])
executable('bench-live', 'bench_live.c', dependencies : [flightstand_dep])
executable('bench-discrete', 'bench_discrete.c', dependencies : [flightstand_dep])
executable('bench-udp', 'bench_udp.c', dependencies : [flightstand_dep])
executable('bench-process', 'bench_process.c', dependencies : [flightstand_dep])
