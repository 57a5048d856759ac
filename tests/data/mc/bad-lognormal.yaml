name: a lognormal around zero (caught when the sampler resolves it)
model: ../../../models/kroeger-ch7.yaml
thrust: {shape: step, peak: 2800}
stabilizer: {kind: damper, attach: M2, omega: 20}
uncertainty:
  params:
    - {path: sensors.force_bias, dist: lognormal, sigma: 0.1}
