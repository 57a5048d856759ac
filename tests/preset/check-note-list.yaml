# bad: a check's note is a list, not text (line 6, col 13)
model: ../../models/kroeger-ch7.yaml
thrust: {shape: step, peak: 2800}
stabilizer: {kind: damper, attach: M2, omega: 20}
checks:
  - {note: [a, b], metric: x0_pp, max: 0.04}
