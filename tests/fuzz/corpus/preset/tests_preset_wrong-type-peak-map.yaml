# bad: thrust.peak is a mapping (line 5, col 10: its first key)
model: ../../models/kroeger-ch7.yaml
thrust:
  shape: step
  peak: {value: 2800}
