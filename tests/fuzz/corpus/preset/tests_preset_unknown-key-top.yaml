# bad: unknown top-level key 'colour' (line 4, col 1)
model: ../../models/kroeger-ch7.yaml
thrust: {shape: step, peak: 2800}
colour: red
