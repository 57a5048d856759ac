# A good preset with an inline two-mass model (base of the bad inline fixtures).
name: good inline
model:
  units: {system: lbf-in-s, g: 386.0}
  vehicle:
    masses:
      - {name: M1, m: 1.5}
      - {name: M2, m: 1.0}
    links:
      - {a: M1, b: M2, k: 2.0e5, c: 15}
    attach: M2
  motor: {mass: 0.5, link: {k: 5.0e5, c: 15}}
  strut: {k: 7.06e5}
thrust: {shape: step, peak: 2800}
stabilizer: {kind: damper, attach: M1, omega: 20}
run: {mode: stand, duration: 0.01, output_rate: 1000}
