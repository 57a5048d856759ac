# bad: no thrust section (reported at the root mapping, line 2, col 1)
model: ../../models/kroeger-ch7.yaml
run: {duration: 0.01}
