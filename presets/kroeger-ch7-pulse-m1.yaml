# Figure 7-11: "Response of Vehicle to Pulse: Stabilized and Balanced at
# e = 0.998 and f = 1.000 (Stabilizer on M1)" (Kroeger 1964, List of Figures).
# Text: "The rise time for the step and pulse functions are very nearly zero";
# the full-duration curves were "all set at a total impulse of 2800
# pound-seconds", so 2800 lbf for 1 s.  Omega = 20 rad/s (eq. 7.17).
# The text's "never greater than 0.04 inches peak to peak" does not hold for
# this figure in flightstand's exact equations (0.0487 in): see "The pulse
# case (Figures 7-11, 7-12)" in docs/physics.md for what was tested.
name: Kroeger Figure 7-11 (pulse, stabilizer on M1)
model: ../models/kroeger-ch7.yaml
thrust: {shape: pulse, peak: 2800, duration: 1.0}
stabilizer: {kind: damper, attach: M1, omega: 20}
reference: {e: 0.998, f: 1.000}
run: {mode: stand, duration: 3.0, output_rate: 10000}
checks:
  # Kroeger's bound.  It FAILS here, on purpose: an ideal pulse at the
  # caption's e = 0.998 gives 0.0487 in (0.0434 at e = 1).  `expect: fail`
  # reports it as an expected failure, so `check` passes the preset.
  - metric: x0_pp
    max: 0.04
    expect: fail
    note: >-
      Kroeger: "never greater than 0.04 inches peak to peak". Fails: the
      exact equations give 0.0487 in. Only an effective e of 1.0015 to
      1.0027 (the dial reading 0.998), pulse edges of 13.8 ms or more, or
      a recorder corner under 21 Hz would bring it under 0.04; none fits
      the text (docs/physics.md, "The pulse case")
  # What flightstand computes (an independent model agrees to 4 digits).
  - metric: x0_pp
    min: 0.0482
    max: 0.0492
    note: flightstand's own figure at the caption's conditions, 0.0487 in
