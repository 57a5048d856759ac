# The Chapter VII vehicle with M3 deleted: M1-M2 and M4-M5 are two pieces
# (Kroeger Figure 7-2's chain broken in the middle).  `check` refuses it;
# split-vehicle-intended.yaml says it is meant.
name: Chapter VII vehicle without M3
model:
  units: {system: lbf-in-s, g: 386.0}
  vehicle:
    masses:
      - {name: M1, m: 1.554}
      - {name: M2, m: 1.295}
      - {name: M4, m: 0.777}
      - {name: M5, m: 0.518}
    links:
      - {a: M1, b: M2, k: 2.0e5, c: 15}
      - {a: M4, b: M5, k: 5.0e5, c: 15}
    attach: M5
  motor: {mass: 0.518, isp: 250, link: {k: 5.0e5, c: 15}}
  strut: {transducer_k: 1.0e6, actuator_k: 2.4e6}
thrust: {shape: trapezoid, peak: 2800, rise: 0.001, fall: 0.001, impulse: 2800}
stabilizer: {kind: damper, attach: M2, omega: 20}
reference: {e: 0.998, f: 1.000}
run: {mode: stand, duration: 0.2, output_rate: 2000}
