# Figures B-11 and B-12: "Effect of Variation of f in Equation (B.2) for
# Sample Problem with Step Input" and "System Response to Step Input"
# (Kroeger 1964, List of Figures).  The Figure B-8 stand check (eqs.
# B.8-B.25): "A step input was used to excite the system", the
# stabilizer-damper on M1 (x_in of eq. B.21) "with the design natural
# frequency set at 20 radians per second" (eq. B.24), the reference at its
# theoretical setting ("The theoretical setting was 0.1765 (e = 1.0000) but
# balance was attained at 0.1769 (e = 1.0023)" on Kroeger's analog).
# Chapter VIII on Figure B-11: "a one hundred percent error in motor mass
# estimation causes around a seven percent error in x0 position";
# `flightstand sweep` on this preset runs f over 0, 0.5, 1, 2 (x0_pp
# +13.5 % at f = 0, -7.7 % at f = 2).
name: Kroeger Figures B-11/B-12 (stand check, step)
model: ../models/kroeger-appb.yaml
thrust: {shape: step, peak: 2800}
stabilizer: {kind: damper, attach: M1, omega: 20}
reference: {e: 1.000, f: 1.000}
run: {mode: stand, duration: 2.0, output_rate: 5000}
sweep:
  params: ["reference.f=0,0.5,1,2"]
  metrics: [x0_pp, x0_max_abs, T_ind_err_rel]
