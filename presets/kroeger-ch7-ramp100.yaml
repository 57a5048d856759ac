# Figure 7-17: "Response of Vehicle to 0.100 Second Rise Time Thrust Curve.
# Stabilized and Balanced at e = 0.998 and f = 1.000. Stabilizer on M2"
# (Kroeger 1964).  Rise and fall 0.100 s, total impulse 2800 lbf*s (text on
# Figure 7-4), Omega = 20 rad/s (eq. 7.17).
name: Kroeger Figure 7-17 (0.100 s ramp)
model: ../models/kroeger-ch7.yaml
thrust:
  {shape: trapezoid, peak: 2800, rise: 0.100, fall: 0.100, impulse: 2800}
stabilizer: {kind: damper, attach: M2, omega: 20}
reference: {e: 0.998, f: 1.000}
run: {mode: stand, duration: 3.0, output_rate: 10000}
checks:
  - {metric: x0_pp, max: 0.04}
