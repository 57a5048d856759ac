# The Appendix B stand check of Figure B-8 (eqs. B.3-B.25): a two-mass
# vehicle (M1, M2) with the motor on the strut at M2.
name: Kroeger Figure B-8 stabilizer-damper model
units:
  system: lbf-in-s
  g: 386.0
vehicle:
  masses:
    - {name: M1, weight: 1800}   # 1800/386 lbf*s^2/in
    - {name: M2, weight: 200}    # 200/386
  links:
    - {a: M1, b: M2, k: 5.0e5, c: 15}   # K12, C12
  attach: M2
motor:
  weight: 200                    # M_m = 200/386
strut:
  k: 7.06e5                      # K_mO (eq. B.4)
  # The analog link is stated as Figure B-8 gives it (eq. B.7); the flight
  # link follows from it in series with K_mO (about 5.0e5).
  analog_link: {k: 17.15e5, c: 15}
