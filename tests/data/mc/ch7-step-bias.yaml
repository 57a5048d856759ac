# Figure 7-14's step firing with a load cell whose zero is uncertain: it
# drifts upward by up to 150 lbf (2.5 % of the 6000 lbf cell), uniformly; the
# bias is there from power-on, the motor fires 0.5 s later.  The nominal
# balance ignores the bias; tune --robust accounts for it.
name: Chapter VII step, uncertain load-cell bias
model: ../../../models/kroeger-ch7.yaml
thrust: {shape: step, peak: 2800, start: 0.5}
stabilizer: {kind: damper, attach: M2, omega: 20}
reference: {e: 1.0, f: 1.000}
run: {mode: stand, duration: 3.5, output_rate: 1000}
uncertainty:
  samples: 24
  seed: 1
  scheme: lhs
  metrics: [x0_pp, x0_final_abs]
  params:
    - {path: sensors.force_bias, dist: uniform, min: 0, max: 150}
