# bad: unknown check metric (line 5, col 14)
model: ../../models/kroeger-ch7.yaml
thrust: {shape: step, peak: 2800}
checks:
  - {metric: x0_peak, max: 0.04}
