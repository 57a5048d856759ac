# Figure 7-14: effect of e on the vehicle response to a step input (no step
# down); stabilizer on M2, f balanced at 1.000.  Try --set reference.e=1.002.
name: Kroeger Figure 7-14 (step, e = 0.998)
model: ../models/kroeger-ch7.yaml
thrust: {shape: step, peak: 2800}
stabilizer: {kind: damper, attach: M2, omega: 20}
reference: {e: 0.998, f: 1.000}
run: {mode: stand, duration: 3.0, output_rate: 1000}
checks:
  - {metric: x0_pp, max: 0.04}
