# Appendix B, Figures B-5 to B-7: the two-mass stability model of Figure B-1
# in the analog (eq. B.1, x_g'' = e P/(M1 + M2)): M1 = 1800/386 tied to the
# reference by the simple stabilizer S_k, S_c (eq. 6.12), M2 = 200/386
# carrying P(t) on K = 5e5, C = 15; a 5 ms thrust build-up.  `flightstand
# sweep` on this preset varies e and S_k as Kroeger's potentiometers did:
# the low-frequency amplitude falls to zero and changes sign as e passes the
# tuned value, for each S_k.
name: Kroeger Figures B-5 to B-7 (e x S_k, simple stabilizer)
model:
  units: {system: lbf-in-s, g: 386.0}
  vehicle:
    masses: [{name: M1, weight: 1800}]
    links: []
    attach: M1
  motor:
    weight: 200                 # M2 of Figure B-1 carries P(t)
    link: {k: 5.0e5, c: 15}
  strut: {k: 7.06e5}
thrust: {shape: trapezoid, peak: 2800, rise: 0.005, fall: 0.005, burn_time: 10.0}
stabilizer: {kind: simple, attach: M1, sk: 1.012, sc: 1.0}
reference: {e: 1.0026, f: 1.0}
run: {mode: analog, duration: 2.0, output_rate: 1000}
sweep:
  params: ["reference.e=0.995:1.005:21", "stabilizer.sk=1.005:1.03:21"]
  metrics: [drift_signed, drift_amplitude, x0_final]
