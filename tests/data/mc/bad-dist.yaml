name: a normal without its spread
model: ../../../models/kroeger-ch7.yaml
thrust: {shape: step, peak: 2800}
stabilizer: {kind: damper, attach: M2, omega: 20}
uncertainty:
  samples: 10
  params:
    - {path: motor.mass, dist: normal, min: 0.4}
