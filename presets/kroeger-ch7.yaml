# Figure 7-15: "Response of Vehicle to 0.001 Second Rise Time Thrust Curve.
# Stabilized and Balanced at e = 0.998 and f = 1.000. Stabilizer on M2"
# (Kroeger 1964).  Text: the ramp curves ("positive ramp, constant thrust,
# and negative ramp") "were all set at a total impulse of 2800
# pound-seconds"; "The maximum excursion of x0 was seen to be 0.035 inches
# from Figure 7-15" (flightstand: max |x0| 0.0317 in, peak to peak 0.0397).
name: Kroeger Figure 7-15 (0.001 s ramp)
model: ../models/kroeger-ch7.yaml
thrust:
  shape: trapezoid
  peak: 2800          # lbf
  rise: 0.001         # s
  fall: 0.001
  impulse: 2800       # lbf*s (Figure 7-4)
stabilizer:
  kind: damper
  attach: M2
  omega: 20           # rad/s (eq. 7.17)
reference: {e: 0.998, f: 1.000}
run:
  mode: stand
  duration: 3.0
  output_rate: 10000
checks:
  - {metric: x0_pp, max: 0.04}   # "never greater than 0.04 inches peak to peak"
