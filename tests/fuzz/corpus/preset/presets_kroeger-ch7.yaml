# Figure 7-15: response of the vehicle to a 0.001 s rise time thrust curve,
# stabilized and balanced at e = 0.998, f = 1.000, stabilizer on M2.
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
