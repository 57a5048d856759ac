# bad: unknown key 'peek' in thrust (line 6, col 3)
model: ../../models/kroeger-ch7.yaml
thrust:
  shape: step
  peak: 2800
  peek: 2800
