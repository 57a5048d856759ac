# bad: mass M2 has neither m nor weight (line 6, col 10: the item)
model:
  vehicle:
    masses:
      - {name: M1, m: 1.5}
      - {name: M2}
    links:
      - {a: M1, b: M2, k: 2.0e5}
    attach: M2
  motor: {mass: 0.5, link: {k: 5.0e5}}
  strut: {k: 7.06e5}
thrust: {shape: step, peak: 2800}
