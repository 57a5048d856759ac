# A two-mass undamped free-free system with a known closed form: motor M_m on
# a spring k to one vehicle mass M1, a thrust step at t = 0.01 s.
name: two-mass closed form
model:
  units: {system: lbf-in-s}
  vehicle:
    masses: [{name: M1, m: 2.0}]
    links: []
    attach: M1
  motor:
    mass: 0.5
    link: {k: 1.0e5, c: 0}
  strut: {k: 1.0e6}
thrust: {shape: step, peak: 1000, start: 0.01}
stabilizer: {enabled: false}
reference: {e: 1, f: 1}
run: {mode: flight, duration: 0.2, output_rate: 5000, rtol: 1.0e-11, atol: 1.0e-15}
