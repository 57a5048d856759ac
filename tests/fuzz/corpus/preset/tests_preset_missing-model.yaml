# bad: no model (reported at the root mapping, line 2, col 1)
name: no model
thrust: {shape: step, peak: 2800}
