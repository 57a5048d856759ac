# The Figure 7-15 preset over 0.05 s at 1 kHz: cheap enough for a 41 x 21
# sweep in a test (861 runs).
name: Figure 7-15, first 0.05 s
model: ../../models/kroeger-ch7.yaml
thrust: {shape: trapezoid, peak: 2800, rise: 0.001, fall: 0.001, impulse: 2800}
stabilizer: {kind: damper, attach: M2, omega: 20}
reference: {e: 0.998, f: 1.000}
run: {mode: stand, duration: 0.05, output_rate: 1000}
sweep:
  params: ["reference.e=0.99:1.01:41", "reference.f=0.95:1.05:21"]
  metrics: [x0_pp]
