# bad: the thrust table file does not exist (thrust.file, line 3, col 30)
model: ../../models/kroeger-ch7.yaml
thrust: {shape: table, file: no-such-table.csv}
stabilizer: {attach: M2}
