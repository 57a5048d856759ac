# bad: the model file does not exist (line 2, col 8)
model: ../../models/no-such-model.yaml
thrust: {shape: step, peak: 2800}
