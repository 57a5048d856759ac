# bad: thrust has no value (null); reported at its key (line 3, col 1)
model: ../../models/kroeger-ch7.yaml
thrust:
stabilizer: {attach: M2}
