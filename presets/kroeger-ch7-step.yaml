# Figure 7-14: "Effect of e on Vehicle Response to Step Input. Stabilizer on
# M2 and f Balanced at 1.000" (Kroeger 1964, List of Figures).  A 2800 lbf
# step "with no step-down", Omega = 20 rad/s (eq. 7.17).  The figure varies
# e; this preset runs the e = 0.998 of the other captions, and `flightstand
# sweep` on it runs e from 0.994 to 1.006.  Text: "The optimum setting of e
# is seen to be in the vicinity of 0.998 to 1.000 to minimize this maximum
# excursion"; in flightstand's exact equations the drift changes sense
# between e = 1.000 and 1.001 and x0 peak to peak is least near e = 1.003.
# Try --set reference.e=1.002.
name: Kroeger Figure 7-14 (step, e = 0.998)
model: ../models/kroeger-ch7.yaml
thrust: {shape: step, peak: 2800}
stabilizer: {kind: damper, attach: M2, omega: 20}
reference: {e: 0.998, f: 1.000}
run: {mode: stand, duration: 3.0, output_rate: 1000}
checks:
  - {metric: x0_pp, max: 0.04}
sweep:
  params: ["reference.e=0.994:1.006:13"]
  metrics: [x0_max_abs, x0_final, drift_signed]
