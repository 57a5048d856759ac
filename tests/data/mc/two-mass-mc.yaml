# The two-mass model of tests/data/stand/two-mass.yaml (motor M_m = 0.5 on a
# spring k = 1e5 to one vehicle mass M1 = 2, free flight, undamped) under a
# thrust step T = 1000: the link force is F(t) = T M1/(M1 + M_m) (1 - cos wt),
# so F_max = 2 T M1 / (M1 + M_m) in closed form (peak at t = pi/w after the
# step, inside the 12 ms run for any M1 near 2).  The output rate is high so
# that the sampled peak is within 2e-5 of the true one.
name: two-mass closed form, tolerance study
model:
  units: {system: lbf-in-s}
  vehicle:
    masses: [{name: M1, m: 2.0}]
    links: []
    attach: M1
  motor:
    mass: 0.5
    link: {k: 1.0e5, c: 0}
  strut: {k: 1.0e6}
thrust: {shape: step, peak: 1000, start: 0.001}
stabilizer: {enabled: false}
reference: {e: 1, f: 1}
run: {mode: flight, duration: 0.012, output_rate: 50000, rtol: 1.0e-10, atol: 1.0e-14}
checks:
  - {metric: F_max, max: 1615.384615384615}   # F_max at M1 = 2.1: 2000 x 2.1 / 2.6
uncertainty:
  samples: 1000
  seed: 1
  scheme: random
  metrics: [F_max]
  params:
    - {path: vehicle.masses.M1.m, dist: normal, sigma: 0.02}
