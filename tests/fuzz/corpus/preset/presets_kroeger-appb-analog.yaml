# Appendix B, Figures B-3 to B-6: the two-mass stability model of Figure B-1
# (M1 = 1800/386, M2 = 200/386 the motor, K = 5e5, C = 15) in the analog with
# the ideal reference x_g'' = e P/(M1 + M2) (eq. B.1) and the simple
# stabilizer S_k, S_c on M1 (eq. 6.12).  e = 1.0026 unbalances it on purpose.
name: Kroeger Figure B-5 (analog, S_k = S_c = 1.012, e = 1.0026)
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
