# Figure B-3: "Response of Fourth Order System to Various Input.
# (e = 1.0026, Sc = Sk = 1.012)" (Kroeger 1964, List of Figures), with the
# input the rest of Appendix B uses: "the five millisecond rise time similar
# to thrust build-up of a solid rocket motor" ("only the thrust curve is used
# throughout the remaining data"), P = 2800 lbf ("P(t) = 2800/40, allowing
# 70 volts").  The two-mass stability model of Figure B-1 (M1 = 1800/386,
# M2 = 200/386 the motor, K = 5e5, C = 15) in the analog with the ideal
# reference x_g'' = e P/(M1 + M2) (eq. B.1) and the simple stabilizer S_k,
# S_c on M1 (eq. 6.12); "This value of e was chosen to intentionally
# unbalance the system."  Figures B-4 to B-6 vary S_c, e and S_k from here;
# their "thrust curve terminations are not step downs but computer resets",
# so the fall at 1 s is the end of the run.
name: Kroeger Figure B-3 (analog, S_k = S_c = 1.012, e = 1.0026)
model:
  units: {system: lbf-in-s, g: 386.0}
  vehicle:
    masses: [{name: M1, weight: 1800}]
    links: []
    attach: M1
  motor:
    weight: 200
    link: {k: 5.0e5, c: 15}
  strut: {k: 7.06e5}
thrust:
  # the 5 ms build-up of Figure B-3, 2800 lbf
  {shape: trapezoid, peak: 2800, rise: 0.005, fall: 0.005, burn_time: 1.0}
stabilizer: {kind: simple, attach: M1, sk: 1.012, sc: 1.012}
reference: {e: 1.0026, f: 1.0}
run: {mode: analog, duration: 1.0, output_rate: 2000}
