# Figure 7-13: "Effect of f on Vehicle Response to Step Input. Stabilizer on
# M2 and e Balanced at 0.998" (Kroeger 1964, List of Figures).  A 2800 lbf
# step (rise "very nearly zero"), Omega = 20 rad/s (eq. 7.17).  Chapter IX:
# "at f = 0.95, a maximum error of five percent may be seen to exist between
# the values of T(t) and T(t) ind".  Chapter VII: "The fifty percent change
# in f caused only approximately a five percent change in the x0 amplitude";
# `flightstand sweep` on this preset runs f from 0.5 to 1 (x0_pp moves 0.1 %,
# the low-frequency swing drift_amplitude 7 %, T_ind the full 50 %).
name: Kroeger Figure 7-13 (step, f = 0.95)
model: ../models/kroeger-ch7.yaml
thrust: {shape: step, peak: 2800}
stabilizer: {kind: damper, attach: M2, omega: 20}
reference: {e: 0.998, f: 0.95}
run: {mode: stand, duration: 1.0, output_rate: 10000}
checks:
  - {metric: T_ind_err_rel, min: 0.045, max: 0.055}
sweep:
  params: ["reference.f=0.5:1.0:6"]
  metrics: [x0_pp, drift_amplitude, T_ind_err_rel]
