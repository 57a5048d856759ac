# Figure 7-12: pulse response, stabilizer moved to M2 (compare Figure 7-11).
name: Kroeger Figure 7-12 (pulse, stabilizer on M2)
model: ../models/kroeger-ch7.yaml
thrust: {shape: pulse, peak: 2800, duration: 1.0}
stabilizer: {kind: damper, attach: M2, omega: 20}
reference: {e: 1.000, f: 1.000}
run: {mode: stand, duration: 3.0, output_rate: 10000}
checks:
  - {metric: x0_pp, max: 0.04}
