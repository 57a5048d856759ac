#!/usr/bin/env bash
# test_recipes.sh - docs/hacking.md's recipes, each applied as written to a
# scratch copy of the tree, built and used: a throwaway screen, metric and
# thrust-curve format.  A recipe that needs another file than the ones it
# names does not build or does not work here, and this test says which.
# The screen recipe also shows that a new screen changes at most two
# goldens (tabbar.txt and help.txt) and adds its own.
#
# usage: tests/recipes/test_recipes.sh path/to/flightstand SOURCE_ROOT
. "$(dirname "$0")/../cli/lib.sh" recipes "$@"

command -v git >/dev/null && [ -e "$ROOT/.git" ] ||
	{ echo "ok - recipes skipped: not a git checkout"; exit 0; }
SRC=$TMP/src
mkdir -p "$SRC"
# the tracked files as they are in the working tree
git -C "$ROOT" ls-files -z | (cd "$ROOT" && xargs -0 cp --parents -t "$SRC")
cd "$SRC" || exit 2
# edit FILE PYTHON-EXPR-ON-s: one recipe step, which must change the file
edit() {
	python3 - "$1" "$2" <<'PY' || exit 1
import sys
p, expr = sys.argv[1], sys.argv[2]
s = open(p).read()
n = eval(expr)
if n == s:
    sys.exit("recipe step changed nothing in " + p)
open(p, "w").write(n)
PY
}

# ---- Adding a screen: screen_NAME.c, X(NAME) in TUI_SCREEN_LIST, meson
cat >ui/tui/screen_hello.c <<'C'
/* screen_hello.c - a throwaway screen (tests/recipes). */
#include <stdlib.h>

#include "tui/tui.h"

static const tui_binding hello_keys[] = {{0, ACT_NONE, NULL}};

static void *hello_create(tui_app *app)
{
	(void)app;
	return calloc(1, 1);
}

static void hello_destroy(void *st)
{
	free(st);
}

static void hello_draw(tui_app *app, void *st, tui_rect r)
{
	(void)st;
	tui_print(r.y, r.x, r.w, 0, "hello from a new screen: e = %g",
		  app->cfg.reference.e);
}

const tui_screen_ops tui_screen_hello = {
	.name = "Hello",
	.keys = hello_keys,
	.create = hello_create,
	.destroy = hello_destroy,
	.draw = hello_draw,
};
C
edit ui/tui/screens.c 's.replace("X(live)", "X(live) X(hello)", 1)'
edit ui/tui/meson.build "s.replace(\"'screen_live.c',\", \"'screen_live.c',\\n  'screen_hello.c',\", 1)"
printf 'F9\n' >tests/tui/keys/hello.keys

# ---- Adding a metric: the field in fs_summary, computed, X(name)
edit src/sim/run.h 's.replace("\tdouble x0_pp;", "\tdouble x0_pp;\n\tdouble x0_pp_twice; /* recipe test */", 1)'
edit src/sim/run.c 's.replace("\tout->x0_pp = a->x0_hi - a->x0_lo;\n", "\tout->x0_pp = a->x0_hi - a->x0_lo;\n\tout->x0_pp_twice = 2 * out->x0_pp;\n", 1)'
edit src/model/metric.h 's.replace("\tX(x0_max_abs,", "\tX(x0_pp_twice, \"length\", \"twice x0 p-p (recipe test)\") \\\n\tX(x0_max_abs,", 1)'

# ---- Adding a thrust-curve format: enum + row (format.[ch]), reader + row
# (curvefile.c); the throwaway one reads CSV syntax under another name
edit src/files/format.h 's.replace("\tFS_FORMAT_COUNT", "\tFS_FORMAT_THR,\n\tFS_FORMAT_COUNT", 1)'
edit src/files/format.c 's.replace("\t[FS_FORMAT_YAML] =", "\t[FS_FORMAT_THR] = {FS_FORMAT_THR, \"thr\", {\".thr\", NULL}, \"recipe table, lbf\", 1, 0, \"lbf\"},\n\t[FS_FORMAT_YAML] =", 1)'
edit src/files/curvefile.c 's.replace("\t{FS_FORMAT_ENG, read_eng},", "\t{FS_FORMAT_ENG, read_eng},\n\t{FS_FORMAT_THR, read_csv},", 1)'

if ! { meson setup "$TMP/b" -Dtests=false >"$TMP/setup.log" 2>&1 &&
	ninja -C "$TMP/b" >"$TMP/build.log" 2>&1; }; then
	flunk "recipes: the tree with a new screen, metric and format builds" \
		"$(grep -m5 -E 'error|Error' "$TMP/setup.log" "$TMP/build.log")"
	finish
	exit
fi
pass "recipes: the tree with a new screen, metric and format builds"
NEW=$TMP/b/ui/cli/flightstand
export LC_ALL=C.UTF-8

# the screen: its tab, F9 shows it, and only two goldens change
"$NEW" tui presets/kroeger-ch7.yaml --size 100x30 --keys tests/tui/keys/hello.keys \
	--dump "$TMP/hello.txt" 2>"$TMP/hello.err"
if grep -q "8 Hello" "$TMP/hello.txt" && grep -q "hello from a new screen: e = 0.998" "$TMP/hello.txt"; then
	pass "recipes: a new screen is one file, one row, one build line: its tab and F9 show it"
else
	flunk "recipes: a new screen is one file, one row, one build line" "$(head -3 "$TMP/hello.txt")" "$(cat "$TMP/hello.err")"
fi
FS_TUI_UPDATE_GOLDEN=1 bash tests/tui/test_golden.sh "$NEW" . >"$TMP/golden.log" 2>&1
changed=$(cd "$SRC" && for g in tests/tui/golden/*.txt; do
	cmp -s "$g" "$ROOT/$g" 2>/dev/null || echo "$(basename "$g")"; done | sort | tr '\n' ' ')
if [ "$changed" = "hello.txt help.txt tabbar.txt " ]; then
	pass "recipes: the new screen changes two goldens (help, tabbar) and adds its own"
else
	flunk "recipes: the new screen changes two goldens (help, tabbar) and adds its own" "changed or added: $changed"
fi

# the metric: in run's JSON, check, sweep --metric
json=$("$NEW" run presets/kroeger-ch7.yaml --json - 2>"$TMP/m.err")
if python3 -c "import json,sys; d=json.loads(sys.argv[1]); s=d.get('summary',d); assert abs(s['x0_pp_twice']-2*s['x0_pp'])<=1e-15*s['x0_pp']" "$json" 2>"$TMP/m.py" &&
	"$NEW" sweep presets/kroeger-ch7.yaml --param reference.e=0.998:1.0:2 --metric x0_pp_twice >"$TMP/sw.out" 2>>"$TMP/m.err"; then
	pass "recipes: a new metric is a field, its computation and X(): run --json and sweep --metric read it"
else
	flunk "recipes: a new metric is a field, its computation and X()" "$(cat "$TMP/m.py" "$TMP/m.err" | head -5)"
fi

# the format: the same table as .thr and as .csv give the same thrust
printf 'time,thrust\n0,0\n0.001,2800\n1,2800\n1.001,0\n' >"$TMP/t.csv"
cp "$TMP/t.csv" "$TMP/t.thr"
a=$("$NEW" run presets/kroeger-ch7.yaml --set thrust.shape=table --set thrust.file="$TMP/t.csv" --json - 2>"$TMP/f.err" | grep '"x0_pp"')
b=$("$NEW" run presets/kroeger-ch7.yaml --set thrust.shape=table --set thrust.file="$TMP/t.thr" --json - 2>>"$TMP/f.err" | grep '"x0_pp"')
if [ -n "$a" ] && [ "$a" = "$b" ] && "$NEW" thrust --check "$TMP/t.thr" >/dev/null 2>>"$TMP/f.err"; then
	pass "recipes: a new curve format is a row and a reader: a preset's thrust.file and thrust --check read it"
else
	flunk "recipes: a new curve format is a row and a reader" "csv '$a' thr '$b'" "$(head -3 "$TMP/f.err")"
fi
finish
