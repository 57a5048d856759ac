# bad: unknown key 'mas' in a mass item (line 7, col 25)
model:
  vehicle:
    masses:
      - {name: M1, m: 1.5}
      - {name: M2, m: 1.0,
                        mas: 2}
    links:
      - {a: M1, b: M2, k: 2.0e5}
    attach: M2
  motor: {mass: 0.5, link: {k: 5.0e5}}
  strut: {k: 7.06e5}
thrust: {shape: step, peak: 2800}
