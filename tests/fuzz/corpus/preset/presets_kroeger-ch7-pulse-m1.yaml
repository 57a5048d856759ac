# Figure 7-11: pulse response (2800 lbf for 1 s, impulse 2800 lbf*s), stabilizer on M1.
name: Kroeger Figure 7-11 (pulse, stabilizer on M1)
model: ../models/kroeger-ch7.yaml
thrust: {shape: pulse, peak: 2800, duration: 1.0}
stabilizer: {kind: damper, attach: M1, omega: 20}
reference: {e: 1.000, f: 1.000}
run: {mode: stand, duration: 3.0, output_rate: 10000}
checks:
  - {metric: x0_pp, max: 0.04}
