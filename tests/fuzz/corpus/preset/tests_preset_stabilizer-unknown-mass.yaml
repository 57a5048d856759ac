# bad: stabilizer attached to unknown mass M9 (line 6, col 11)
model: ../../models/kroeger-ch7.yaml
thrust: {shape: step, peak: 2800}
stabilizer:
  kind: damper
  attach: M9
