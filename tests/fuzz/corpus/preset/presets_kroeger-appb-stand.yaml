# Figures B-11/B-12: the Figure B-8 stand check excited by a step, stabilizer
# damper (Omega = 20 rad/s, eq. B.24) on M1, reference tuned.
name: Kroeger Figure B-11 (stand check, step)
model: ../models/kroeger-appb.yaml
thrust: {shape: step, peak: 2800}
stabilizer: {kind: damper, attach: M1, omega: 20}
reference: {e: 1.000, f: 1.000}
run: {mode: stand, duration: 2.0, output_rate: 5000}
