# Figure 7-12: "Response of Vehicle to Pulse: Stabilized and Balanced at
# e = 0.998 and f = 1.000 (Stabilizer on M2)" (Kroeger 1964, List of
# Figures; the scan reads "f ≈ 1.000").  The same pulse as Figure 7-11
# (2800 lbf for 1 s, rise "very nearly zero"), the stabilizer moved from x1
# to x2 (Omega = 20 rad/s, eq. 7.17).  See "The pulse case (Figures 7-11,
# 7-12)" in docs/physics.md.
name: Kroeger Figure 7-12 (pulse, stabilizer on M2)
model: ../models/kroeger-ch7.yaml
thrust: {shape: pulse, peak: 2800, duration: 1.0}
stabilizer: {kind: damper, attach: M2, omega: 20}
reference: {e: 0.998, f: 1.000}
run: {mode: stand, duration: 3.0, output_rate: 10000}
checks:
  - metric: x0_pp
    max: 0.04
    note: >-
      Kroeger: "never greater than 0.04 inches peak to peak". Passes by
      0.0003 in only: 0.0397 in at e = 0.998, over 0.04 for e below 0.9979
      (docs/physics.md, "The pulse case")
  - metric: x0_pp
    min: 0.0392
    max: 0.0402
    note: flightstand's own figure at the caption's conditions, 0.0397 in
