name: uncertainty on a field that does not exist
model: ../../../models/kroeger-ch7.yaml
thrust: {shape: step, peak: 2800}
stabilizer: {kind: damper, attach: M2, omega: 20}
uncertainty:
  params:
    - {path: motor.mas, dist: normal, sigma: 0.01}
