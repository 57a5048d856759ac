# The classroom tour of Kroeger 1964 (docs/tour.md): one step per result of
# the seed, each a shipped preset (read, never written: the TUI saves edits
# to a copy), the figure or equation it reproduces, the caption as the List
# of Figures gives it, the screen and the keys that show it, and what to
# look at.  A step is one entry under steps:; preset: is relative to this
# file, set: is a list of PATH=VALUE overrides (as --set), screen: one of
# Model, Stabilizer, Thrust, Run, Sweep, Stability, Live.
title: "Kroeger 1964: an active thrust stand, figure by figure"
steps:
  - figure: Figure 7-15
    title: the 0.001 s ramp, the stand's design case
    caption: "Response of Vehicle to 0.001 Second Rise Time Thrust Curve. Stabilized and Balanced at e = 0.998 and f = 1.000. Stabilizer on M2"
    preset: ../presets/kroeger-ch7.yaml
    screen: Run
    keys: "r runs again; + and - zoom in time, Left/Right pan; Up/Down pick a strip"
    look: "x0, the actuator's position, stays within Kroeger's 0.04 in peak to peak (he reads 0.035 in; the summary's x0_pp is flightstand's figure). The thrust rises in 1 ms, yet the vehicle masses ring at the stand's elastic modes, not at the motor's."
    cli: flightstand run presets/kroeger-ch7.yaml --plot fig7-15.svg

  - figure: Figure 7-11
    title: a pulse, the stabilizer on M1
    caption: "Response of Vehicle to Pulse: Stabilized and Balanced at e = 0.998 and f = 1.000 (Stabilizer on M1)"
    preset: ../presets/kroeger-ch7-pulse-m1.yaml
    screen: Run
    keys: "r runs; the Checks box under the summary shows the 0.04 in bound failing"
    look: "The 2800 lbf, 1 s pulse steps up and down with no rise time. With the stabilizer on M1 the x0 excursion is about 0.049 in: over Kroeger's 0.04 in. The failure is deliberate; docs/physics.md, 'The pulse case', weighs the readings of the seed that could explain it."
    cli: flightstand check presets/kroeger-ch7-pulse-m1.yaml

  - figure: Figure 7-12
    title: the same pulse, the stabilizer on M2
    caption: "Response of Vehicle to Pulse: Stabilized and Balanced at e = 0.998 and f = 1.000 (Stabilizer on M2)"
    preset: ../presets/kroeger-ch7-pulse-m2.yaml
    screen: Run
    keys: "r runs; compare x0 with the step before (the tour's < goes back)"
    look: "Moving the stabilizer from M1 to M2 brings x0 to about 0.040 in: the bound holds, by 0.0003 in only."
    cli: flightstand check presets/kroeger-ch7-pulse-m2.yaml

  - figure: Figure 7-13
    title: the motor-mass estimate f
    caption: "Effect of f on Vehicle Response to Step Input. Stabilizer on M2 and e Balanced at 0.998"
    preset: ../presets/kroeger-ch7-f095.yaml
    screen: Sweep
    keys: "r runs the sweep of f from 0.5 to 1.0; Up/Down walk the results, l loads a row into the Run screen"
    look: "T_ind_err_rel, the indicated thrust's error, is 1 - f: the preset's own f = 0.95 gives the five percent Chapter IX reads (its check). x0_pp hardly moves (0.0318 in): f changes what the stand indicates, not how the vehicle moves."
    cli: flightstand sweep presets/kroeger-ch7-f095.yaml

  - figure: Figure 7-14
    title: the reference's tuning e, a family of steps
    caption: "Effect of e on Vehicle Response to Step Input. Stabilizer on M2 and f Balanced at 1.000"
    preset: ../presets/kroeger-ch7-step.yaml
    screen: Sweep
    keys: "r runs e from 0.994 to 1.006; l loads the selected e into the Run screen (5 then shows it)"
    look: "drift_signed changes sign between e = 1.000 and 1.001, and x0_final falls steadily as e rises: Kroeger's optimum of e = 0.998 to 1.000 is where the drift is smallest. Away from it x0 drifts off, one way or the other."
    cli: flightstand sweep presets/kroeger-ch7-step.yaml

  - figure: Figure 7-14
    title: one member of the family, e = 1.002
    caption: "Effect of e on Vehicle Response to Step Input (the curve at e = 1.002)"
    preset: ../presets/kroeger-ch7-step.yaml
    set: [reference.e=1.002]
    screen: Run
    keys: "r runs; e and E step e down and up by the step shown, s switches fine/coarse"
    look: "The reference now over-corrects: drift_signed is +0.0043 in against -0.011 in at e = 0.998, and x0 ends at 0.010 in instead of 0.024 in. Press e to step back toward 0.998 and watch the drift turn."
    cli: flightstand run presets/kroeger-ch7-step.yaml --set reference.e=1.002

  - figure: Figure 7-16
    title: the 0.010 s ramp
    caption: "Response of Vehicle to 0.010 Second Rise Time Thrust Curve. Stabilized and Balanced at e = 0.998 and f = 1.000. Stabilizer on M2"
    preset: ../presets/kroeger-ch7-ramp010.yaml
    screen: Run
    keys: "r runs; z shows the whole run"
    look: "A slower rise excites the elastic modes less: the ringing of the vehicle masses is smaller than in Figure 7-15."
    cli: flightstand run presets/kroeger-ch7-ramp010.yaml

  - figure: Figure 7-17
    title: the 0.100 s ramp
    caption: "Response of Vehicle to 0.100 Second Rise Time Thrust Curve. Stabilized and Balanced at e = 0.998 and f = 1.000. Stabilizer on M2"
    preset: ../presets/kroeger-ch7-ramp100.yaml
    screen: Run
    keys: "r runs; the Thrust screen (3) shows the trapezoid"
    look: "At 0.1 s the rise is slow beside every elastic mode: the response is almost quasi-static, the drift of x0 is what is left."
    cli: flightstand run presets/kroeger-ch7-ramp100.yaml

  - figure: Figure B-3
    title: the two-mass model in the analog
    caption: "Response of Fourth Order System to Various Input. (e = 1.0026, Sc = Sk = 1.012)"
    preset: ../presets/kroeger-appb-analog.yaml
    screen: Run
    keys: "r runs; m switches stand, flight and both"
    look: "Appendix B's check of the analog computer: the two-mass vehicle on the simple stabilizer (S_c = S_k = 1.012) with the 5 ms thrust build-up."
    cli: flightstand run presets/kroeger-appb-analog.yaml

  - figure: Figures B-5 to B-7
    title: the stability map over e and S_k
    caption: "Variation in Fourth Order System Response with Tuning Coefficient e. (Sc = Sk = 1.012)"
    preset: ../presets/kroeger-appb-stability.yaml
    screen: Sweep
    keys: "r runs the 21 x 21 grid; the arrows walk the heat map, l loads a cell"
    look: "Where drift_signed crosses zero the stand neither drifts ahead nor behind: the band of e that S_k allows."
    cli: flightstand sweep presets/kroeger-appb-stability.yaml

  - figure: Figures B-11, B-12
    title: the Figure B-8 stand check
    caption: "Effect of Variation of f in Equation (B.2) for Sample Problem with Step Input"
    preset: ../presets/kroeger-appb-stand.yaml
    screen: Sweep
    keys: "r runs f = 0, 0.5, 1, 2; l loads a row"
    look: "T_ind_err_rel is 0 at f = 1 and |1 - f| elsewhere: the indicated thrust needs the motor's inertial force M_m x_m'' added with its full weight."
    cli: flightstand sweep presets/kroeger-appb-stand.yaml

  - figure: Chapter VI, eqs. 6.62-6.73
    title: the stabilizer-damper design
    caption: "The stabilizer-damper of Figure 6-7 designed for Omega = 20 rad/s (eq. 7.17)"
    preset: ../presets/kroeger-ch7.yaml
    screen: Stabilizer
    keys: "Up/Down select a field, Enter edits Omega or S_k; the design box follows"
    look: "K = 0.73250 Omega^2 M_vm and M_s = 0.24417 M_vm from the quintic of eq. 6.66; the chart's energy-dissipation curves peak at beta = 1/sqrt(3) for S_k = 1.5, zeta = 1."
    cli: flightstand stabilizer presets/kroeger-ch7.yaml

  - figure: eq. 8.2
    title: the critical sampling period of a digital stand
    caption: "The servo loop J H of eq. 8.2 sampled with a zero-order hold"
    preset: ../presets/kroeger-ch7.yaml
    set: [stability.ts=0.0003]
    screen: Stability
    keys: "Up/Down select T, Enter edits it: try 0.0004; z toggles the hold"
    look: "At T = 0.3 ms the sampled loop is stable (no pole outside the unit circle). The longest stable period is about 0.385 ms (flightstand margins --critical); past it the Routh panel counts poles with |z| > 1."
    cli: flightstand margins --preset presets/kroeger-ch7.yaml --critical 1e-5:1e-2

  - figure: Figure 7-15, stand against flight
    title: the stand-versus-flight ratio
    caption: "The stand's interface force against the vehicle's in free flight (docs/fidelity.md)"
    preset: ../presets/kroeger-ch7.yaml
    screen: Run
    keys: "m until 'both': stand and flight overlaid, the fidelity box under the summary; c switches the compensation"
    look: "The stand's peaks are about 1.10 times the flight's, as 1 + e (M_m - L)/(M_v + L) predicts; the d'Alembert compensation (c) brings the ratio back to 1."
    cli: flightstand fidelity presets/kroeger-ch7.yaml

  - figure: Figure 7-15, live
    title: a live firing on the simulated rig
    caption: "The 0.001 s ramp fired through the real-time loop at 20 kHz behind the interlocks"
    preset: ../presets/kroeger-ch7-live.yaml
    screen: Live
    keys: "a arms (y confirms), f fires, x aborts; c switches to paced simulated time when this machine cannot hold 20 kHz"
    look: "The interlocks box must read OK before f is accepted; the strip charts show x0 command, F and T_ind as the loop runs, and the log it writes replays in flightstand log."
    cli: flightstand live presets/kroeger-ch7-live.yaml --backend sim
