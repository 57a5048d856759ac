# bad: YAML syntax error (flow mapping without a comma, found at line 4, col 4)
model: ../../models/kroeger-ch7.yaml
thrust: {shape: step, peak: 2800
run: {duration: 1}
