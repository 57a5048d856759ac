name: a correlation outside -1..1
model: ../../../models/kroeger-ch7.yaml
thrust: {shape: step, peak: 2800}
stabilizer: {kind: damper, attach: M2, omega: 20}
uncertainty:
  params:
    - {path: motor.mass, dist: normal, sigma: 0.01}
    - {path: motor.isp, dist: normal, sigma: 2}
  correlations:
    - {a: motor.mass, b: motor.isp, rho: 1.5}
