# bad: the thrust table's times decrease (table-nonincreasing.csv line 4)
model: ../../models/kroeger-ch7.yaml
thrust: {shape: table, file: table-nonincreasing.csv}
stabilizer: {attach: M2}
