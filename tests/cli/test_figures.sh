#!/usr/bin/env bash
# test_figures.sh - the loop's figures for a report (bode, nyquist, pzmap,
# step, margins --plot; ui/cli/loopfig.c) and the report figures of modes,
# psd, fidelity and log: the points drawn are the frequency response that
# margins reports (its gain and phase margins read back from the plotted
# samples agree with margins' own to 0.1 %), a known loop gives MATLAB's
# documented margins, a zeta = 0.009 mode is drawn smooth, and each SVG
# parses as SVG (W3C SVG 1.1), is under 1 MB and has one legend entry per
# line drawn.
#
# usage: tests/cli/test_figures.sh path/to/flightstand SOURCE_ROOT
. "$(dirname "$0")/lib.sh" figures "$@"

P=presets/kroeger-ch7.yaml
# MATLAB's margin example (Control System Toolbox, `margin` reference
# page): L(s) = 1 / (s (s + 1) (s + 2)), "Gm = 6 (15.56 dB) at 1.414
# rad/s, Pm = 53.4 deg at 0.446 rad/s".  From first principles: the phase
# -90 - atan w - atan(w/2) is -180 where w w/2 = 1, w = sqrt 2, and there
# |L| = 1/(sqrt 2 sqrt 3 sqrt 6) = 1/6; |L| = 1 where x = w^2 solves
# x^3 + 5 x^2 + 4 x - 1 = 0, and the phase margin is 90 - atan w - atan(w/2).
L3='--zpk ;0,-1,-2;1'

# crossings FILE.csv KIND: the margins read from a figure's own points by
# linear interpolation in log w between the two samples that bracket each
# crossing: "gm_db w" at phase = -180 deg + k 360, "pm_deg w" at 0 dB
# (bode's CSV), or "gm w" / "pm w" from the Nyquist points (re, im).
crossings() {
	python3 - "$1" "$2" <<'PY'
import csv, math, sys
rows = [list(map(float, r)) for r in list(csv.reader(open(sys.argv[1])))[1:]]
kind = sys.argv[2]
def lerp(a, b, u): return a + u * (b - a)
out = []
if kind == "bode":
    for (w0, g0, p0), (w1, g1, p1) in zip(rows, rows[1:]):
        k = round((p0 + 180) / 360)
        c = -180 + 360 * k
        if (p0 - c) * (p1 - c) < 0:
            u = (c - p0) / (p1 - p0)
            out.append("gm %.10g %.10g" % (-lerp(g0, g1, u), math.exp(lerp(math.log(w0), math.log(w1), u))))
        if g0 * g1 < 0:
            u = -g0 / (g1 - g0)
            ph = lerp(p0, p1, u)
            pm = (ph + 180 + 180) % 360 - 180
            out.append("pm %.10g %.10g" % (pm, math.exp(lerp(math.log(w0), math.log(w1), u))))
else:  # nyquist: re, im
    for (w0, x0, y0), (w1, x1, y1) in zip(rows, rows[1:]):
        if y0 * y1 < 0:
            u = -y0 / (y1 - y0)
            x = lerp(x0, x1, u)
            if x < 0:
                out.append("gm %.10g %.10g" % (-20 * math.log10(-x), math.exp(lerp(math.log(w0), math.log(w1), u))))
        m0, m1 = math.hypot(x0, y0), math.hypot(x1, y1)
        if (m0 - 1) * (m1 - 1) < 0:
            u = (1 - m0) / (m1 - m0)
            x, y = lerp(x0, x1, u), lerp(y0, y1, u)
            pm = math.degrees(math.atan2(y, x)) + 180
            pm = (pm + 180) % 360 - 180
            out.append("pm %.10g %.10g" % (pm, math.exp(lerp(math.log(w0), math.log(w1), u))))
print("\n".join(out))
PY
}

# agree NAME CROSSINGS MARGINS.json: the smallest gain and phase margins of
# margins --json (value and frequency) each found among the crossings read
# from the plotted points, within 0.1 %.
agree() {
	local name=$1 cr=$2 js=$3 why
	why=$(python3 - "$cr" "$js" <<'PY'
import json, sys
cr = [l.split() for l in open(sys.argv[1]) if l.strip()]
m = json.load(open(sys.argv[2]))
bad = []
for kind, v, w in (("gm", m["gm_db"], m["gm_freq"]), ("pm", m["pm_deg"], m["pm_freq"])):
    if v is None or w is None:
        if any(c[0] == kind for c in cr):
            bad.append("%s: margins has none, the figure does" % kind)
        continue
    near = [c for c in cr if c[0] == kind and abs(float(c[2]) - w) <= 1e-3 * w]
    if not near:
        bad.append("%s: no crossing near %.6g rad/s among %s" % (kind, w, cr[:8]))
        continue
    fv = float(near[0][1])
    if abs(fv - v) > 1e-3 * abs(v):
        bad.append("%s: %.6g from the figure, %.6g from margins" % (kind, fv, v))
    else:
        print("%s %.5g (margins %.5g) at %.5g rad/s" % (kind, fv, v, float(near[0][2])), file=sys.stderr)
print("; ".join(bad))
PY
2>"$TMP/agree.txt")
	if [ -z "$why" ]; then pass "$name: $(tr '\n' ';' <"$TMP/agree.txt")"; else flunk "$name" "$why"; fi
}

# 1. MATLAB's documented margins, from first principles here.
run_fs margins $L3 --json "$TMP/m3.json"
why=$(python3 - "$TMP/m3.json" <<'PY'
import json, math, sys
m = json.load(open(sys.argv[1]))
# x^3 + 5 x^2 + 4 x - 1 = 0 by bisection on [0, 1]
lo, hi = 0.0, 1.0
for _ in range(200):
    mid = 0.5 * (lo + hi)
    if mid ** 3 + 5 * mid ** 2 + 4 * mid - 1 > 0: hi = mid
    else: lo = mid
wc = math.sqrt(lo)
pm = 90 - math.degrees(math.atan(wc)) - math.degrees(math.atan(wc / 2))
want = {"gm_db": 20 * math.log10(6), "gm_freq": math.sqrt(2), "pm_deg": pm, "pm_freq": wc}
bad = ["%s %.8g, first principles %.8g" % (k, m[k], v) for k, v in want.items()
       if abs(m[k] - v) > 1e-6 * abs(v)]
# MATLAB's printed digits: 15.56 dB at 1.414 rad/s, 53.4 deg at 0.446 rad/s
printed = {"gm_db": (15.56, 0.005), "gm_freq": (1.414, 0.0005), "pm_deg": (53.4, 0.05), "pm_freq": (0.446, 0.0005)}
bad += ["%s %.6g, MATLAB prints %g" % (k, m[k], v) for k, (v, tol) in printed.items()
        if abs(m[k] - v) > tol]
print("; ".join(bad))
PY
)
if [ "$rc" -eq 0 ] && [ -z "$why" ]; then
	pass "margins of 1/(s(s+1)(s+2)): GM 6 (15.563 dB) at sqrt 2 rad/s, PM 53.41 deg at 0.4457 rad/s, as MATLAB's margin example and first principles"
else
	flunk "margins of 1/(s(s+1)(s+2)) as MATLAB's margin example" "exit $rc" "$why"
fi

# 2. The Bode and Nyquist figures' points are margins' frequency response.
run_fs bode $L3 --csv "$TMP/b3.csv" --plot "$TMP/b3.svg"
crossings "$TMP/b3.csv" bode >"$TMP/b3.cr"
agree "bode of 1/(s(s+1)(s+2)): GM and PM read from the plotted points agree with margins to 0.1 %" \
	"$TMP/b3.cr" "$TMP/m3.json"
run_fs nyquist $L3 --csv "$TMP/n3.csv" --plot "$TMP/n3.svg"
crossings "$TMP/n3.csv" nyquist >"$TMP/n3.cr"
agree "nyquist of 1/(s(s+1)(s+2)): the real-axis crossing (-1/6) and the unit-circle crossing agree with margins to 0.1 %" \
	"$TMP/n3.cr" "$TMP/m3.json"
"$FS" margins --preset $P --json "$TMP/m715.json" >/dev/null
run_fs bode --preset $P --csv "$TMP/b715.csv"
crossings "$TMP/b715.csv" bode >"$TMP/b715.cr"
agree "bode of the Figure 7-15 stand loop: its smallest phase margin (-6.39 deg at 309 rad/s) read from the plotted points agrees with margins to 0.1 %" \
	"$TMP/b715.cr" "$TMP/m715.json"
run_fs nyquist --preset $P --csv "$TMP/n715.csv"
crossings "$TMP/n715.csv" nyquist >"$TMP/n715.cr"
agree "nyquist of the Figure 7-15 stand loop: the same from the Nyquist points" \
	"$TMP/n715.cr" "$TMP/m715.json"

# 3. A zeta = 0.009 mode (the 49 Hz mode of the stand is 0.0086, `modes`)
# is drawn smooth: L = w_n^2 / (s (s^2 + 2 zeta w_n s + w_n^2)) with
# w_n = 309 rad/s; no Bode step over 0.5 dB or 1 deg, no Nyquist chord over
# 1/150 of the 4-unit view inside it; the 200 points of a plain grid
# (nichols --csv, the same range) are far coarser there.
LZ='--num 95481 --den "1 5.562 95481 0"'
eval "\"$FS\" bode $LZ --csv \"$TMP/bz.csv\"" >/dev/null
eval "\"$FS\" nyquist $LZ --csv \"$TMP/nz.csv\"" >/dev/null
eval "\"$FS\" nichols $LZ --csv \"$TMP/gz.csv\"" >/dev/null
why=$(python3 - "$TMP/bz.csv" "$TMP/nz.csv" "$TMP/gz.csv" <<'PY'
import csv, math, sys
rd = lambda f: [list(map(float, r)) for r in list(csv.reader(open(f)))[1:]]
b, nq, g = rd(sys.argv[1]), rd(sys.argv[2]), rd(sys.argv[3])
near = lambda w: 200 <= w <= 500
db = max(abs(q[1] - p[1]) for p, q in zip(b, b[1:]) if near(p[0]))
dg = max(abs(q[2] - p[2]) for p, q in zip(b, b[1:]) if near(p[0]))
ch = max(math.hypot(q[1] - p[1], q[2] - p[2]) for p, q in zip(nq, nq[1:])
         if near(p[0]) and math.hypot(p[1], p[2]) <= 4 and math.hypot(q[1], q[2]) <= 4)
gdb = max(abs(q[1] - p[1]) for p, q in zip(g, g[1:]) if near(p[0]))
bad = []
if db > 0.5 + 1e-9 or dg > 1 + 1e-9: bad.append("bode steps %.3g dB, %.3g deg" % (db, dg))
if ch > 4 / 150 + 1e-9: bad.append("nyquist chord %.4g" % ch)
if gdb < 2: bad.append("the 200-point grid is not coarser (%.3g dB)" % gdb)
print("; ".join(bad) if bad else "ok %.3g dB %.3g deg, chord %.4g; grid %.3g dB" % (db, dg, ch, gdb))
PY
)
case $why in ok*) pass "zeta = 0.009 mode drawn smooth: $why" ;; *) flunk "zeta = 0.009 mode drawn smooth" "$why" ;; esac

# 4. Every figure: an SVG (root svg in the W3C namespace), under 1 MB, in
# each legend (PLplot draws its white background box first) one entry per
# labelled line, the entries named, and no point of a curve under it.
# legend FILE ENTRIES...: the texts inside the legend boxes, all of them,
# are exactly ENTRIES ("|"-separated per legend box, in page order).
legend() {
	python3 - "$@" <<'PY'
import re, sys, xml.etree.ElementTree as ET
f, want = sys.argv[1], sys.argv[2:]
import os
size = os.path.getsize(f)
if size >= 1000000: print("%d bytes, want < 1 MB" % size); sys.exit()
try: root = ET.parse(f).getroot()
except Exception as e: print("not XML: %s" % e); sys.exit()
if root.tag != "{http://www.w3.org/2000/svg}svg": print("root %s, not svg" % root.tag); sys.exit()
ns = "{http://www.w3.org/2000/svg}"
boxes = []
for pl in root.iter(ns + "polyline"):
    if pl.get("fill", "").upper() == "#FFFFFF":
        pts = [tuple(map(float, p.split(","))) for p in pl.get("points").split()]
        xs, ys = [p[0] for p in pts], [p[1] for p in pts]
        boxes.append((min(xs), max(xs), min(ys), max(ys), []))
for t in root.iter(ns + "text"):
    m = re.search(r"matrix\(([^)]*)\)", t.get("transform", ""))
    if not m: continue
    e, fy = map(float, m.group(1).split()[4:6])
    for b in boxes:
        if b[0] <= e <= b[1] and b[2] <= fy <= b[3]:
            txt = "".join(t.itertext()).strip()
            if len(txt) > 1:  # a marker's glyph is not an entry's text
                b[4].append(txt)
got = ["|".join(b[4]) for b in boxes]
if got != want: print("legends %s, want %s" % (got, want)); sys.exit()
# it hides nothing: no vertex of a line drawn in colour (the data, not the
# black box and ticks) inside a legend's box, but for the legend's own
# samples and glyphs (lines wholly inside it)
hidden = 0
for pl in root.iter(ns + "polyline"):
    if pl.get("stroke", "").upper() in ("#000000", "#FFFFFF"): continue
    pts = [tuple(map(float, q.split(","))) for q in pl.get("points").split()]
    for b in boxes:
        inside = [b[0] < x < b[1] and b[2] < y < b[3] for x, y in pts]
        if not all(inside): hidden += sum(inside)
if hidden: print("%d points of the curves under a legend" % hidden)
PY
}
check_fig() {
	local name=$1 file=$2
	shift 2
	local why
	why=$(legend "$file" "$@")
	if [ -z "$why" ]; then pass "$name: SVG, $(stat -c %s "$file") bytes, legend ${*// /_}"; else flunk "$name" "$why"; fi
}
check_fig "bode --plot" "$TMP/b3.svg" \
	"|L(jw)||0 dB|gain margin (smallest 15.56 dB at 1.414 rad/s)" \
	"arg L(jw)|-180 deg (+ k 360)|phase margin (smallest 53.41 deg at 0.4457 rad/s)"
check_fig "nyquist --plot" "$TMP/n3.svg" "L(jw), w > 0|L(-jw), w < 0|-1: N = 0 ccw"
run_fs margins $L3 --plot "$TMP/mg.svg"
if [ "$rc" -eq 0 ] && cmp -s "$TMP/mg.svg" "$TMP/b3.svg"; then pass "margins --plot draws the same Bode figure as bode --plot"
else flunk "margins --plot draws bode's figure" "exit $rc"; fi
run_fs pzmap $L3 --plot "$TMP/pz.svg" --csv "$TMP/pz.csv"
check_fig "pzmap --plot" "$TMP/pz.svg" "closed-loop poles|imaginary axis (stability boundary)"
# the closed loop of 1/(s(s+1)(s+2)) is 1/(s^3 + 3 s^2 + 2 s + 1): its
# poles are the roots of that cubic (numpy-free: Newton from the CSV's)
why=$(python3 - "$TMP/pz.csv" <<'PY'
import csv, sys
r = [row for row in list(csv.reader(open(sys.argv[1])))[1:]]
bad = []
for kind, re_, im_ in r:
    s = complex(float(re_), float(im_))
    v = s ** 3 + 3 * s ** 2 + 2 * s + 1
    if kind != "pole" or abs(v) > 1e-9: bad.append("%s %s: residual %.3g" % (kind, s, abs(v)))
print("; ".join(bad) if len(r) == 3 else "%d rows, want 3 poles" % len(r))
PY
)
[ -z "$why" ] && pass "pzmap: the 3 closed-loop poles are the roots of s^3 + 3 s^2 + 2 s + 1" || flunk "pzmap poles" "$why"
run_fs step $L3 --plot "$TMP/st.svg" --json "$TMP/st.json"
check_fig "step --plot" "$TMP/st.svg" "y(t)|final value 1|peak 1.1446 at 6.081 s"
# the step response against the closed-form one of 1/(s^3 + 3 s^2 + 2 s +
# 1) by residues: y(t) = 1 + sum_i e^{p_i t} / (p_i q'(p_i)), q the cubic
why=$(python3 - "$TMP/st.json" <<'PY'
import cmath, json, sys
j = json.load(open(sys.argv[1]))
q = lambda s: s ** 3 + 3 * s ** 2 + 2 * s + 1
ps = [complex(0.4, 0.9) ** k for k in range(3)]  # Durand-Kerner
for _ in range(500):
    ps = [p - q(p) / ((p - ps[(i + 1) % 3]) * (p - ps[(i + 2) % 3])) for i, p in enumerate(ps)]
dq = lambda s: 3 * s ** 2 + 6 * s + 2
worst = 0
for t, y in zip(j["t_s"], j["y"]):
    yc = 1 + sum(cmath.exp(p * t) / (p * dq(p)) for p in ps).real
    worst = max(worst, abs(y - yc))
print("" if worst < 1e-9 else "largest difference %.3g" % worst)
PY
)
[ -z "$why" ] && pass "step: the closed loop's response equals the closed form by residues (1e-9)" || flunk "step response" "$why"
run_fs modes $P --plot "$TMP/modes.svg"
check_fig "modes --plot" "$TMP/modes.svg" "flight, free-free|stand, stabilizer off|stand, with stabilizer"
run_fs psd $P --channel xdd_m --plot "$TMP/psd.svg"
check_fig "psd --plot" "$TMP/psd.svg" "xdd_m (Welch)|spectral peaks"
run_fs fidelity presets/kroeger-ch7-ramp010.yaml --plot "$TMP/fid.svg"
check_fig "fidelity --plot" "$TMP/fid.svg" \
	"modal amplitude ratio|predicted at ignition, 1.09980|predicted at burnout, 1.09421" \
	"peak|peak to peak|RMS|predicted at ignition, 1.09980|predicted at burnout, 1.09421"
"$FS" live presets/kroeger-ch7-live.yaml --backend sim --free-run --duration 0.5 --log "$TMP/f.log" >/dev/null 2>&1
run_fs log "$TMP/f.log" --plot "$TMP/log.svg"
check_fig "log --plot of a live firing: x0 command, F, T_ind from the log's records" "$TMP/log.svg" \
	"x0 command (written)|x0 (the analog)" "F (measured)|T (the rig's)" "T_ind|T (the rig's)"
if python3 - "$TMP/log.svg" <<'PY'
import sys, xml.etree.ElementTree as ET
r = ET.parse(sys.argv[1]).getroot()
texts = ["".join(t.itertext()).strip() for t in r.iter("{http://www.w3.org/2000/svg}text")]
title = [t for t in texts if t.startswith("Kroeger Figure 7-15 (0.001 s ramp), live on the sim rig: live firing on sim at 20000 Hz")]
sys.exit(0 if title and {"x0 [in]", "F [lbf]", "T_ind [lbf]", "firing time t [s]"} <= set(texts) else 1)
PY
then
	pass "log --plot: titled with the preset's name, axes in its units"
else flunk "log --plot title and units"; fi

# 5. Titles carry the overrides; --plot-size and --font-scale are honoured.
run_fs bode --preset $P --set reference.e=1.002 --plot "$TMP/e.svg" --plot-size 1600x1000 --font-scale 1.6
if [ "$rc" -eq 0 ] && python3 - "$TMP/e.svg" <<'PY'
import sys, xml.etree.ElementTree as ET
r = ET.parse(sys.argv[1]).getroot()
texts = " ".join("".join(t.itertext()) for t in r.iter("{http://www.w3.org/2000/svg}text"))
ok = (r.get("width"), r.get("height")) == ("1600pt", "1000pt") and "with reference.e=1.002" in texts \
     and "Kroeger Figure 7-15 (0.001 s ramp), stand loop" in texts
sys.exit(0 if ok else 1)
PY
then pass "bode --plot: 1600x1000, titled with the preset's name and --set reference.e=1.002"
else flunk "bode --plot title, size" "exit $rc"; fi
run_fs step $L3 --delay 0.1
if [ "$rc" -eq 2 ] && grep -q "^flightstand step: --delay: a continuous loop with a transport lag is a delay equation; sample it (--ts T)" "$TMP/err"; then pass "step of a continuous loop with a lag is refused (exit 2)"
else flunk "step with a lag" "exit $rc" "$(cat "$TMP/err")"; fi

finish
