# Figure 7-14's step firing (e = 0.998, f = 1, stabilizer on M2) under the
# tolerances of its inputs: how likely is x0 to stay within 0.04 in peak to
# peak, and which tolerance matters most for where the actuator ends?
# flightstand mc presets/kroeger-ch7-tolerance.yaml
name: Kroeger Figure 7-14 step under tolerances
model: ../models/kroeger-ch7.yaml
thrust: {shape: step, peak: 2800}
stabilizer: {kind: damper, attach: M2, omega: 20}
reference: {e: 0.998, f: 1.000}
run: {mode: stand, duration: 3.0, output_rate: 1000}
checks:
  - {metric: x0_pp, max: 0.04}
  - {metric: x0_final_abs, max: 0.0239}
uncertainty:
  samples: 200
  seed: 1
  scheme: lhs
  metrics: [x0_final_abs, x0_pp, drift_amplitude, T_ind_err_rel]
  params:
    # the motor-mass estimate of the inertial-force term, +-5 % at 3 sigma
    - {path: sensors.mass_error, dist: normal, tol: 0.05, k: 3}
    # load cell: scale +-1 %, bias +-10 lbf at 3 sigma
    - {path: sensors.force_scale, dist: normal, tol: 0.01, k: 3}
    - {path: sensors.force_bias, dist: uniform, tol: 10}
    # the motor's mass and specific impulse, +-2 % and +-3 %
    - {path: motor.mass, dist: normal, tol: 0.02, relative: true}
    - {path: motor.isp, dist: truncnormal, tol: 0.03, relative: true, min: 230, max: 270}
    # stiffnesses, +-1 % (lognormal: they stay positive)
    - {path: vehicle.links.M1-M2.k, dist: lognormal, tol: 0.01, relative: true}
    - {path: vehicle.links.M4-M5.k, dist: lognormal, tol: 0.01, relative: true}
    - {path: strut.actuator_k, dist: lognormal, tol: 0.01, relative: true}
