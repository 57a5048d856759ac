# The Chapter VII space vehicle, motor and simulator strut (Kroeger 1964,
# Figures 7-2, 7-3, 7-5, 7-6; Table 7-1; eqs. 7.1-7.18).
name: Kroeger Chapter VII vehicle
units:
  system: lbf-in-s
  g: 386.0            # in/s^2; the seed writes masses as weight/386
vehicle:
  # M1..M5 = 0.518 x (3, 2.5, 2, 1.5, 1) lbf*s^2/in (M_v = 5.18, eq. 7.14:
  # 1/M_v = 0.193044); eq. 7.8: K12/M1 = 1.287e5, 1/M1 = 0.6435.
  masses:
    - {name: M1, m: 1.554}
    - {name: M2, m: 1.295}
    - {name: M3, m: 1.036}
    - {name: M4, m: 0.777}
    - {name: M5, m: 0.518}
  # chain K12..K45 = 2, 3, 4, 5 x 1e5 lbf/in, all C = 15 lbf*s/in (eqs. 7.8-7.12)
  links:
    - {a: M1, b: M2, k: 2.0e5, c: 15}
    - {a: M2, b: M3, k: 3.0e5, c: 15}
    - {a: M3, b: M4, k: 4.0e5, c: 15}
    - {a: M4, b: M5, k: 5.0e5, c: 15}
  attach: M5          # the motor rides on M5 (Figure 7-3)
motor:
  mass: 0.518         # M_m0 = 200 lbf / 386
  isp: 250            # s: 1/(250 x 386) = 1.036e-5 per lbf*s (eq. 7.14)
  link: {k: 5.0e5, c: 15}   # flight link K_5m, C_5m (Figure 7-3)
strut:
  transducer_k: 1.0e6 # 6000 lbf load cell, 0.006 in rated deflection
  actuator_k: 2.4e6   # 4 E A / L, E = 2e5 psi, A = 1.5 in^2, L = 0.5 in (eq. 7.6)
  # K_om = 7.06e5 in series; analog link K_5O = 17.142e5, C_5O = 176.3 are
  # derived from the flight link by eq. 7.7.
