# bad: thrust.shape square (line 4, col 10)
model: ../../models/kroeger-ch7.yaml
thrust:
  shape: square
  peak: 2800
