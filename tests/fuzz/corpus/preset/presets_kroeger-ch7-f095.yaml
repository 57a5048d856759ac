# Figure 7-13: effect of the mass ratio parameter f on T_ind (step input).
# At f = 0.95 the indicated thrust is off by 5 % of peak (Chapter IX).
name: Kroeger Figure 7-13 (step, f = 0.95)
model: ../models/kroeger-ch7.yaml
thrust: {shape: step, peak: 2800}
stabilizer: {kind: damper, attach: M2, omega: 20}
reference: {e: 1.000, f: 0.95}
run: {mode: stand, duration: 1.0, output_rate: 10000}
checks:
  - {metric: T_ind_err_rel, min: 0.045, max: 0.055}
