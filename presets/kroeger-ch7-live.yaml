# Figure 7-15 on the simulated rig in live mode: the 0.001 s ramp of
# presets/kroeger-ch7.yaml (e = 0.998, f = 1.000, stabilizer on M2), the
# stand computer at 20 kHz behind the interlocks.
#   flightstand live presets/kroeger-ch7-live.yaml --backend sim --log fig715.log
# The model computer (live.computer: model, the default) gives the motor the
# continuous analog's x0 and F within 0.005 % at 20 kHz; the held computer
# (live.computer: held) rings longer, 33 % high (docs/live.md, "The
# computer"), so the x0 check of the offline preset is not repeated here.
name: Kroeger Figure 7-15 (0.001 s ramp), live on the sim rig
model: ../models/kroeger-ch7.yaml
thrust:
  shape: trapezoid
  peak: 2800          # lbf
  rise: 0.001         # s
  fall: 0.001
  impulse: 2800       # lbf*s
stabilizer:
  kind: damper
  attach: M2
  omega: 20           # rad/s (eq. 7.17)
reference: {e: 0.998, f: 1.000}
run:
  mode: stand
  duration: 3.0
  output_rate: 20000
live:
  rate: 20000             # Hz
  warmup: 0.05            # s of tare and timing before arming
  stroke: 0.25            # in, |x0 command|
  rate_limit: 10          # in/s, also the trip ramp to hold
  hold: 0                 # in
  force_limit: 6000       # lbf (peak strut force of the run: about 3880)
  load_cell_rating: 10000 # lbf
  accel_limit: 50000      # in/s^2
  stale_periods: 4
  overrun_policy: trip
  overrun_limit: 3
  adc_bits: 16
  force_range: 10000      # lbf full scale
  accel_range: 50000      # in/s^2 full scale
  delay_samples: 0
checks:
  - {metric: T_ind_err_rel, max: 0.01}   # indicated thrust within 1 % of peak
  - {metric: F_max, max: 6000}
