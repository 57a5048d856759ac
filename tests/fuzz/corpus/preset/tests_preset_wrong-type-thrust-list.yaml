# bad: thrust is a list (line 3, col 10: its first item)
model: ../../models/kroeger-ch7.yaml
thrust: [step, 2800]
