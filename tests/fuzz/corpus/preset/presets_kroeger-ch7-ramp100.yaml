# Figure 7-17: 0.100 s rise time thrust curve, e = 0.998, f = 1.000, stabilizer on M2.
name: Kroeger Figure 7-17 (0.100 s ramp)
model: ../models/kroeger-ch7.yaml
thrust:
  {shape: trapezoid, peak: 2800, rise: 0.100, fall: 0.100, impulse: 2800}
stabilizer: {kind: damper, attach: M2, omega: 20}
reference: {e: 0.998, f: 1.000}
run: {mode: stand, duration: 3.0, output_rate: 10000}
checks:
  - {metric: x0_pp, max: 0.04}
