#!/usr/bin/env bash
# test_plot.sh - --plot FILE.svg|png|pdf (ui/plot, PLplot): the figure's
# format from its extension, checked against the formats' own specs (the
# SVG root's width/height and its <text> elements, the PNG signature and
# IHDR chunk, the PDF header), the axis labels and title each command
# draws, and the errors: a bad extension is bad input naming --plot, an
# unwritable target is an I/O failure that leaves nothing behind.
#
# usage: tests/cli/test_plot.sh path/to/flightstand SOURCE_ROOT
. "$(dirname "$0")/lib.sh" plot "$@"

# svg_has NAME FILE W H TEXT...: the SVG's root is W x H pt and its <text>
# elements include every TEXT (exact element text).
svg_has() {
	local name=$1 file=$2 w=$3 h=$4
	shift 4
	local why
	why=$(python3 - "$file" "$w" "$h" "$@" <<'PY'
import sys, xml.etree.ElementTree as ET
f, w, h, want = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4:]
try:
    root = ET.parse(f).getroot()
except Exception as e:
    print("not an XML file: %s" % e); sys.exit()
if root.tag != "{http://www.w3.org/2000/svg}svg":
    print("root element is %s, not svg" % root.tag); sys.exit()
if (root.get("width"), root.get("height")) != (w + "pt", h + "pt"):
    print("size %s x %s, want %spt x %spt" % (root.get("width"), root.get("height"), w, h)); sys.exit()
texts = ["".join(e.itertext()).strip() for e in root.iter("{http://www.w3.org/2000/svg}text")]
missing = [t for t in want if t not in texts]
if missing:
    print("no <text> %s among %s" % (missing, texts[:30]))
PY
)
	if [ -z "$why" ]; then pass "$name"; else flunk "$name" "$why"; fi
}

P=presets/kroeger-ch7.yaml

# Figure 7-15 as run --plot: x0, F and T_ind against t, as the seed's strip
# chart (Kroeger 1964, Figure 7-15), titled with the preset's name.
run_fs run $P --plot "$TMP/fig715.svg"
if [ "$rc" -eq 0 ] && [ -s "$TMP/fig715.svg" ]; then
	svg_has "run --plot .svg: 900x700 pt, Figure 7-15's strips x0, F, T_ind against t" \
		"$TMP/fig715.svg" 900 700 "t [s]" "x0 [in]" "F [lbf]" "T_ind [lbf]" \
		"Kroeger Figure 7-15 (0.001 s ramp) (stand mode)" "T (applied)"
else
	flunk "run --plot .svg writes the figure" "exit $rc" "$(head -c 300 "$TMP/err")"
fi

# PNG: the 8-byte signature, then IHDR's big-endian width and height
# (PNG spec, ISO/IEC 15948 §5.2, §11.2.2).
run_fs run $P --plot "$TMP/fig715.png"
why=$(python3 - "$TMP/fig715.png" <<'PY'
import struct, sys
b = open(sys.argv[1], "rb").read(33)
if b[:8] != b"\x89PNG\r\n\x1a\n": print("no PNG signature")
elif b[12:16] != b"IHDR": print("first chunk is not IHDR")
else:
    w, h = struct.unpack(">II", b[16:24])
    if (w, h) != (900, 700): print("%dx%d, want 900x700" % (w, h))
PY
)
if [ "$rc" -eq 0 ] && [ -z "$why" ]; then pass "run --plot .png: a 900x700 PNG (signature, IHDR)"; else flunk "run --plot .png" "exit $rc $why"; fi

run_fs run $P --plot "$TMP/fig715.pdf"
if [ "$rc" -eq 0 ] && head -c 5 "$TMP/fig715.pdf" | grep -q '^%PDF-'; then
	pass "run --plot .pdf: a PDF (%PDF- header, ISO 32000 §7.5.2)"
else
	flunk "run --plot .pdf" "exit $rc"
fi

# The other commands that draw.
run_fs sweep $P --param stabilizer.omega=15:30:4 --metric x0_pp --plot "$TMP/sweep.svg"
[ "$rc" -eq 0 ] && svg_has "sweep --plot: the metric against the axis" "$TMP/sweep.svg" 900 700 \
	"stabilizer.omega" "x0_pp [in]" "x0_pp" || { [ "$rc" -eq 0 ] || flunk "sweep --plot" "exit $rc"; }
run_fs nichols --num 1 --den "1 2 1 0" --plot "$TMP/nichols.svg"
[ "$rc" -eq 0 ] && svg_has "nichols --plot: gain [dB] against phase [deg]" "$TMP/nichols.svg" 900 700 \
	"open-loop phase [deg]" "open-loop gain [dB]" || { [ "$rc" -eq 0 ] || flunk "nichols --plot" "exit $rc"; }
run_fs rlocus --num 1 --den "1 3 2 0" --gains 0.1:10:50 --plot "$TMP/rlocus.svg"
[ "$rc" -eq 0 ] && svg_has "rlocus --plot: the s plane with its imaginary axis" "$TMP/rlocus.svg" 900 700 \
	"Re s [1/s]" "Im s [rad/s]" "imaginary axis" "open-loop poles (K -> 0)" || { [ "$rc" -eq 0 ] || flunk "rlocus --plot" "exit $rc"; }
# the open-loop poles of 1/(s (s+1) (s+2)) drawn where they are: 0, -1, -2
# (the locus's starting points), and no zeros (there are none)
run_fs rlocus --num "1 3" --den "1 3 2 0" --gains 0.1:10:50 --plot "$TMP/rlocus-z.svg"
[ "$rc" -eq 0 ] && svg_has "rlocus --plot: open-loop poles and zeros marked" "$TMP/rlocus-z.svg" 900 700 \
	"open-loop poles (K -> 0)" "open-loop zeros (K -> inf)" || { [ "$rc" -eq 0 ] || flunk "rlocus --plot zeros" "exit $rc"; }
run_fs tsti $P --plot "$TMP/tsti.svg"
[ "$rc" -eq 0 ] && svg_has "tsti --plot: TSTI against f_n" "$TMP/tsti.svg" 900 700 \
	"stand natural frequency f_n [Hz]" "TSTI (peak response / rated thrust)" \
	"band level 1.1" "band level 1.9" || { [ "$rc" -eq 0 ] || flunk "tsti --plot" "exit $rc"; }

# The Nichols chart of the default preset (Figure 7-15's stand loop): the
# critical point, frequency labels, and the locus refined where it turns
# fast.  Measured on the figure's own points (nichols --adaptive prints
# them): near the 49.2 Hz mode (zeta 0.0086, `modes`) no straight segment
# is longer than 2 % of the plot's diagonal, in the figure's axes; the 200
# points of the table (nichols without --adaptive) are far coarser there,
# which the same measure shows.
run_fs nichols --preset $P --plot "$TMP/nichols-715.svg"
[ "$rc" -eq 0 ] && svg_has "nichols --plot: the critical point and frequency labels" "$TMP/nichols-715.svg" 900 700 \
	"critical point (180 deg, 0 dB)" "1 Hz" "10 Hz" "1000 Hz" || { [ "$rc" -eq 0 ] || flunk "nichols --plot preset" "exit $rc"; }
"$FS" nichols --preset $P --adaptive --csv "$TMP/nich-a.csv" && "$FS" nichols --preset $P --csv "$TMP/nich-b.csv"
seg() { python3 - "$1" "$TMP/nich-a.csv" <<'PY'
import sys, csv, math
pts = lambda f: [tuple(map(float, r)) for r in list(csv.reader(open(f)))[1:]]
rows, full = pts(sys.argv[1]), pts(sys.argv[2])
# the figure's axes (cmd_margins.c): the phase over the locus padded 5 %
# a side; the gain clipped to [-120, 60] dB, padded 5 %; a 900 x 700 page
ph = [r[2] for r in full]; g = [r[1] for r in full]
xspan = 1.1 * (max(ph) - min(ph))
glo = max(min(min(g), -6), -120); ghi = min(max(max(g), 6), 60)
yspan = 1.1 * (ghi - glo)
W, H = 900.0, 700.0
worst = 0.0
for a, b in zip(rows, rows[1:]):
    if 40 <= math.sqrt(a[0] * b[0]) / (2 * math.pi) <= 60:
        worst = max(worst, math.hypot((b[2] - a[2]) / xspan * W, (b[1] - a[1]) / yspan * H) / math.hypot(W, H))
print("%.4f" % worst)
PY
}
sa=$(seg "$TMP/nich-a.csv"); sb=$(seg "$TMP/nich-b.csv")
if python3 -c "import sys; sys.exit(0 if float('$sa') < 0.02 and float('$sb') > 0.02 else 1)" 2>/dev/null; then
	pass "nichols --plot: near 49 Hz the longest segment is $sa of the diagonal (< 0.02; the 200-point table: $sb)"
else
	flunk "nichols --plot: no segment over 2 % of the diagonal near 49 Hz" "adaptive '$sa', table '$sb'"
fi

# Figure 7-14's family in one figure: a firing at each e, one legend entry each.
run_fs run presets/kroeger-ch7-step.yaml --plot "$TMP/fam.svg" --vary reference.e=0.99,0.998,1.0
[ "$rc" -eq 0 ] && svg_has "run --plot --vary reference.e=0.99,0.998,1.0: Figure 7-14's family, a legend entry a value" "$TMP/fam.svg" 900 700 \
	"reference.e=0.99" "reference.e=0.998" "reference.e=1.0" \
	"Kroeger Figure 7-14 (step, e = 0.998) (stand mode), reference.e family" || { [ "$rc" -eq 0 ] || flunk "run --plot --vary" "exit $rc $(cat "$TMP/err")"; }
run_fs run presets/kroeger-ch7-step.yaml --vary reference.e=0.99,1.0
if [ "$rc" -eq 2 ] && grep -q -- "--vary draws a family of firings: it needs --plot FILE" "$TMP/err"; then pass "run --vary without --plot is bad input"
else flunk "run --vary without --plot is bad input" "exit $rc" "$(cat "$TMP/err")"; fi
run_fs run presets/kroeger-ch7-step.yaml --plot "$TMP/fam2.svg" --vary reference.e=0.99,x
if [ "$rc" -eq 2 ] && grep -q -- "--vary" "$TMP/err" && [ ! -e "$TMP/fam2.svg" ]; then pass "run --vary with a bad value names --vary, writes nothing"
else flunk "run --vary bad value" "exit $rc" "$(cat "$TMP/err")"; fi

# Titles carry the overrides; --plot-size and --font-scale for slides.
run_fs run presets/kroeger-ch7-step.yaml --set reference.e=1.002 --plot "$TMP/e1002.svg" --plot-size 1600x1000 --font-scale 1.6
[ "$rc" -eq 0 ] && svg_has "run --plot: the title names --set reference.e=1.002; --plot-size 1600x1000" "$TMP/e1002.svg" 1600 1000 \
	"Kroeger Figure 7-14 (step, e = 0.998) (stand mode), with reference.e=1.002" || { [ "$rc" -eq 0 ] || flunk "run --plot title" "exit $rc"; }
run_fs run $P --plot "$TMP/x.svg" --plot-size 12x5000
if [ "$rc" -eq 2 ] && grep -q "^flightstand run: --plot-size: '12x5000': expected WIDTHxHEIGHT" "$TMP/err"; then pass "--plot-size 12x5000 is bad input naming the option"
else flunk "--plot-size 12x5000 is bad input" "exit $rc" "$(cat "$TMP/err")"; fi
run_fs run $P --plot "$TMP/x.svg" --font-scale 20
if [ "$rc" -eq 2 ] && grep -q -- "--font-scale" "$TMP/err"; then pass "--font-scale 20 is bad input naming the option"
else flunk "--font-scale 20 is bad input" "exit $rc" "$(cat "$TMP/err")"; fi
run_fs psd $P --channel xdd_m --plot "$TMP/psd.svg"
[ "$rc" -eq 0 ] && svg_has "psd --plot: the PSD in g^2/Hz against f" "$TMP/psd.svg" 900 700 \
	"f [Hz]" "PSD of xdd_m [g^2/Hz]" || { [ "$rc" -eq 0 ] || flunk "psd --plot" "exit $rc"; }

# Errors.
run_fs run $P --plot "$TMP/fig.gif"
if [ "$rc" -eq 2 ] && grep -q "^flightstand run: --plot: '.*fig.gif': give a file name ending in .svg, .png or .pdf$" "$TMP/err" && [ ! -e "$TMP/fig.gif" ]; then
	pass "--plot FILE.gif is bad input naming --plot (exit 2)"
else
	flunk "--plot FILE.gif is bad input naming --plot" "exit $rc" "$(cat "$TMP/err")"
fi
run_fs run $P --plot "$TMP/nodir/fig.svg"
if [ "$rc" -eq 3 ] && grep -qF "$TMP/nodir/fig.svg: cannot write the plot" "$TMP/err"; then
	pass "--plot into a missing directory fails with exit 3 naming the file"
else
	flunk "--plot into a missing directory fails with exit 3" "exit $rc" "$(cat "$TMP/err")"
fi
echo old >"$TMP/keep.svg"
run_fs run $P --plot "$TMP/keep.svg" --set thrust.peak=-1
if [ "$rc" -eq 2 ] && [ "$(cat "$TMP/keep.svg")" = old ] && [ -z "$(ls -A "$TMP" | grep '^\.keep')" ]; then
	pass "a run that fails leaves the old figure and no temporary file"
else
	flunk "a run that fails leaves the old figure" "exit $rc"
fi
run_fs run $P --plot "$TMP/keep.svg"
if [ "$rc" -eq 0 ] && [ -z "$(ls -A "$TMP" | grep '^\.keep')" ] && head -c 5 "$TMP/keep.svg" | grep -q '<?xml'; then
	pass "--plot replaces an existing file by rename (no temporary file left)"
else
	flunk "--plot replaces an existing file" "exit $rc"
fi

# A 3 s firing's SVG is decimated by pixel column keeping each column's
# first, lowest, highest and last point: under 1 MB, and x0's extremes
# still reach the panel's padded range exactly (1.05/1.1 and 0.05/1.1 of
# its height, as plenv pads 5 %), which a stride decimation would miss.
run_fs run $P --plot "$TMP/dec.svg"
size=$(stat -c %s "$TMP/dec.svg" 2>/dev/null || echo 0)
if [ "$rc" -eq 0 ] && [ "$size" -lt 1000000 ] && python3 - "$TMP/dec.svg" >"$TMP/dec.out" 2>&1 <<'PY'
import re, sys
svg = open(sys.argv[1]).read()
lines = []
for m in re.finditer(r'<polyline(.*?)/>', svg, re.S):
    body = m.group(1)
    st = re.search(r'stroke="(#[0-9A-Fa-f]+)"', body)
    pts = re.search(r'points="([^"]*)"', body)
    if st and pts:
        p = [tuple(map(float, q.split(','))) for q in pts.group(1).split()]
        lines.append((st.group(1).upper(), p))
# horizontal black lines across the whole plot width: the panels' box edges
xs = [p for c, p in lines if c == '#000000' and len(p) == 2 and p[0][1] == p[1][1]]
wmax = max(abs(p[1][0] - p[0][0]) for p in xs)
edges = sorted({round(p[0][1], 2) for p in xs if abs(abs(p[1][0] - p[0][0]) - wmax) < 0.5}, reverse=True)
top, bottom = edges[0], edges[1]  # the first panel (y grows upward in the SVG's group)
ys = [y for c, p in lines if c == '#1F77B4' for (x, y) in p if bottom - 0.5 <= y <= top + 0.5]
rel_hi = (max(ys) - bottom) / (top - bottom)
rel_lo = (min(ys) - bottom) / (top - bottom)
ok = abs(rel_hi - 1.05 / 1.1) < 2e-3 and abs(rel_lo - 0.05 / 1.1) < 2e-3
print("%d points; x0's highest and lowest at %.4f and %.4f of the panel (want %.4f, %.4f)"
      % (len(ys), rel_hi, rel_lo, 1.05 / 1.1, 0.05 / 1.1))
sys.exit(0 if ok else 1)
PY
then
	pass "run --plot fig.svg is $size bytes (< 1 MB) and keeps x0's extremes: $(cat "$TMP/dec.out")"
else
	flunk "run --plot fig.svg is under 1 MB and keeps x0's extremes" "exit $rc, $size bytes" "$(cat "$TMP/dec.out")"
fi

finish
