#!/usr/bin/env bash
# test_golden.sh - golden-screen tests of the TUI's scripted mode: each
# keys/NAME.keys is replayed headlessly on a 100x30 virtual terminal
# (`flightstand tui PRESET --keys FILE --dump OUT`) and the dump is compared
# with golden/NAME.txt.  A keys file's "# args: ..." line adds arguments,
# "# preset: FILE" and "# size: COLSxLINES" replace the defaults, and
# "# sizes: 80x24 120x40" replays it at those sizes too, against
# golden/NAME-80x24.txt and golden/NAME-120x40.txt.
#
# A screen's golden holds the screen's own area (every row but the first);
# the first row, the tab bar that every screen shares, is checked against
# golden/tabbar.txt ("COLS: the bar" per terminal width), so a new screen
# changes tabbar.txt (and help.txt, which lists the screens) and adds its
# own golden, and no other.
#
# usage: tests/tui/test_golden.sh path/to/flightstand SOURCE_ROOT
# FS_TUI_UPDATE_GOLDEN=1 rewrites the golden files instead of comparing.
# Prints "ok - NAME" / "not ok - NAME" per case; exits 1 if any failed.
set -u

if [ $# -ne 2 ]; then
	echo "usage: $0 FLIGHTSTAND SOURCE_ROOT" >&2
	exit 2
fi
FS=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
ROOT=$2
cd "$ROOT" || exit 2
DIR=tests/tui
TMP=$(mktemp -d "${TMPDIR:-/tmp}/fs-tui-golden.XXXXXX")
trap 'rm -rf "$TMP"' EXIT
# braille needs a UTF-8 locale; C.UTF-8 is always there on Debian
export LC_ALL=C.UTF-8
unset NO_COLOR

failed=0
TABBAR=$DIR/golden/tabbar.txt
: >"$TMP/tabbar.new"
# check_tabbar NAME COLS DUMP: the dump's first row against tabbar.txt's
# row for COLS (a terminal too small to draw has a blank first row)
check_tabbar() {
	local name=$1 cols=$2 bar want
	bar=$(head -n 1 "$3")
	[ -z "$bar" ] && return 0
	printf '%s: %s\n' "$cols" "$bar" >>"$TMP/tabbar.new"
	[ "${FS_TUI_UPDATE_GOLDEN:-0}" = 1 ] && return 0
	want=$(sed -n "s/^$cols: //p" "$TABBAR" 2>/dev/null)
	if [ "$bar" = "$want" ]; then
		return 0
	fi
	failed=$((failed + 1))
	echo "not ok - tui golden $name: the tab bar at $cols columns differs from $TABBAR"
	echo "#   want '$want'"
	echo "#   got  '$bar'"
	return 1
}
# every case: a keys file at its size (golden/NAME.txt), and at each of
# its "# sizes:" (golden/NAME-COLSxLINES.txt)
cases() {
	local keys name size
	for keys in "$DIR"/keys/*.keys; do
		name=$(basename "$keys" .keys)
		size=$(sed -n 's/^# size: //p' "$keys")
		echo "$keys $name ${size:-100x30}"
		for size in $(sed -n 's/^# sizes: //p' "$keys"); do
			echo "$keys $name-$size $size"
		done
	done
}
cases >"$TMP/cases"
sha256sum presets/*.yaml models/*.yaml >"$TMP/shipped.sha"
while read -r keys name size; do
	golden=$DIR/golden/$name.txt
	args=$(sed -n 's/^# args: //p' "$keys")
	preset=$(sed -n 's/^# preset: //p' "$keys")
	# shellcheck disable=SC2086
	"$FS" tui "${preset:-presets/kroeger-ch7.yaml}" $args --size "$size" --keys "$keys" \
		--dump "$TMP/$name.txt" 2>"$TMP/$name.err" </dev/null
	rc=$?
	if [ "$rc" -ne 0 ]; then
		failed=$((failed + 1))
		echo "not ok - tui golden $name: exit $rc"
		sed 's/^/#   /' "$TMP/$name.err"
		continue
	fi
	# the final size: the last resize: in the script, else the start size
	cols=$(sed -n 's/^resize:\([0-9]*\)x[0-9]*$/\1/p' "$keys" | tail -n 1)
	[ -n "$cols" ] || cols=$(printf '%s' "$size" | cut -dx -f1)
	check_tabbar "$name" "$cols" "$TMP/$name.txt" || continue
	tail -n +2 "$TMP/$name.txt" >"$TMP/$name.area"
	if [ "${FS_TUI_UPDATE_GOLDEN:-0}" = 1 ]; then
		cp "$TMP/$name.area" "$golden"
		echo "ok - tui golden $name (updated)"
	elif [ ! -f "$golden" ]; then
		failed=$((failed + 1))
		echo "not ok - tui golden $name: no $golden (FS_TUI_UPDATE_GOLDEN=1 writes it)"
	elif diff -u "$golden" "$TMP/$name.area" >"$TMP/$name.diff"; then
		echo "ok - tui golden $name"
	else
		failed=$((failed + 1))
		echo "not ok - tui golden $name: the screen differs from $golden"
		sed 's/^/#   /' "$TMP/$name.diff"
	fi
done <"$TMP/cases"
if [ "${FS_TUI_UPDATE_GOLDEN:-0}" = 1 ]; then
	sort -u "$TMP/tabbar.new" >"$TABBAR"
	echo "ok - tui golden tabbar (updated)"
elif [ -s "$TMP/tabbar.new" ] && [ "$(sort -u "$TMP/tabbar.new")" = "$(sort -u "$TABBAR")" ]; then
	echo "ok - tui golden tabbar: every screen shows the one tab bar of its width"
else
	failed=$((failed + 1))
	echo "not ok - tui golden tabbar: $TABBAR lists widths no screen was drawn at, or none"
fi

# no case wrote a shipped preset or model (save_shipped asks and stops)
if sha256sum --quiet -c "$TMP/shipped.sha" >"$TMP/sha.out" 2>&1; then
	echo "ok - tui golden: presets/ and models/ are byte-identical after every case"
else
	failed=$((failed + 1))
	echo "not ok - tui golden: presets/ and models/ are byte-identical after every case"
	sed 's/^/#   /' "$TMP/sha.out"
fi
# Ctrl-S on a shipped preset (a copy of the data directory's layout):
# n keeps the file, y writes it
mkdir -p "$TMP/data/presets" && cp -r models "$TMP/data/" &&
	cp presets/kroeger-ch7.yaml "$TMP/data/presets/"
for answer in n y; do
	printf 'F5\nE\nCtrl-S\nEnter\n%s\n' "$answer" >"$TMP/ship.keys"
	cp presets/kroeger-ch7.yaml "$TMP/data/presets/kroeger-ch7.yaml"
	"$FS" tui "$TMP/data/presets/kroeger-ch7.yaml" --keys "$TMP/ship.keys" \
		--dump "$TMP/ship-$answer.txt" 2>"$TMP/ship.err" </dev/null
	same=no
	cmp -s presets/kroeger-ch7.yaml "$TMP/data/presets/kroeger-ch7.yaml" && same=yes
	if [ "$answer" = n ] && [ $same = yes ] && grep -q "cancelled" "$TMP/ship-n.txt"; then
		echo "ok - tui: Ctrl-S on a shipped preset asks, and n leaves it as it was"
	elif [ "$answer" = y ] && [ $same = no ] && grep -q "saved $TMP/data/presets/kroeger-ch7.yaml" "$TMP/ship-y.txt" &&
	     "$FS" run "$TMP/data/presets/kroeger-ch7.yaml" --set reference.e=0.999 >/dev/null 2>&1; then
		echo "ok - tui: Ctrl-S on a shipped preset asks, and y overwrites it"
	else
		failed=$((failed + 1))
		echo "not ok - tui: Ctrl-S on a shipped preset asks, and $answer does what it says"
		tail -2 "$TMP/ship-$answer.txt" | sed 's/^/#   | /'
	fi
done

# Ctrl-S keeps the comments: every shipped preset saved (its model
# inline) has every comment of the preset, in order, and of its model
# file; a second save of the saved file is byte for byte the first
for p in presets/*.yaml; do
	b=$(basename "$p" .yaml)
	printf 'Ctrl-S\nCtrl-U\ntext:%s\nEnter\n' "$TMP/$b.saved.yaml" >"$TMP/keep.keys"
	"$FS" tui "$p" --keys "$TMP/keep.keys" --dump "$TMP/keep.txt" </dev/null 2>"$TMP/keep.err"
	rc1=$?
	printf 'Ctrl-S\nCtrl-U\ntext:%s\nEnter\n' "$TMP/$b.again.yaml" >"$TMP/keep.keys"
	"$FS" tui "$TMP/$b.saved.yaml" --keys "$TMP/keep.keys" --dump "$TMP/keep.txt" </dev/null 2>>"$TMP/keep.err"
	rc2=$?
	m=$(sed -n 's/^model: *\([^ #]*\).*/\1/p' "$p")
	if [ $rc1 = 0 ] && [ $rc2 = 0 ] && python3 "$DIR/comments_kept.py" "$TMP/$b.saved.yaml" "$p" ${m:+"presets/$m"} >"$TMP/keep.out" &&
	   cmp -s "$TMP/$b.saved.yaml" "$TMP/$b.again.yaml"; then
		echo "ok - tui: Ctrl-S of $b keeps its $(grep -c '#' "$p") comment lines${m:+ and those of its model}; saved again, the same bytes"
	else
		failed=$((failed + 1))
		echo "not ok - tui: Ctrl-S of $b keeps every comment, and a second save the same bytes"
		sed 's/^/#   /' "$TMP/keep.out" "$TMP/keep.err"
		diff "$TMP/$b.saved.yaml" "$TMP/$b.again.yaml" | head -20 | sed 's/^/#   /'
	fi
done
# and the checker finds a comment lost: the saved file without one
b=kroeger-ch7
grep -v 'lbf\*s (Figure 7-4)' "$TMP/$b.saved.yaml" >"$TMP/lost.yaml"
if ! python3 "$DIR/comments_kept.py" "$TMP/lost.yaml" presets/$b.yaml >"$TMP/lost.out" &&
   grep -q 'missing: presets/kroeger-ch7.yaml: # lbf\*s (Figure 7-4)' "$TMP/lost.out"; then
	echo "ok - tui: the comment check finds a comment a save lost"
else
	failed=$((failed + 1))
	echo "not ok - tui: the comment check finds a comment a save lost"
	sed 's/^/#   /' "$TMP/lost.out"
fi

# the script format: an unknown key name is refused with FILE:LINE:COL
printf 'F5\nNoSuchKey\n' >"$TMP/bad.keys"
if "$FS" tui presets/kroeger-ch7.yaml --keys "$TMP/bad.keys" --dump "$TMP/bad.txt" 2>"$TMP/bad.err"; then
	failed=$((failed + 1)); echo "not ok - tui script: an unknown key is refused"
elif grep -q "bad.keys:2:1: unknown key 'NoSuchKey'" "$TMP/bad.err"; then
	echo "ok - tui script: an unknown key is refused naming FILE:LINE:COL"
else
	failed=$((failed + 1)); echo "not ok - tui script: an unknown key is refused naming FILE:LINE:COL"
	sed 's/^/#   /' "$TMP/bad.err"
fi
# a preset that does not load: exit 2 with the core's message, terminal untouched
if "$FS" tui tests/tui/no-such-preset.yaml --keys "$DIR/keys/run.keys" 2>"$TMP/np.err"; then
	failed=$((failed + 1)); echo "not ok - tui: a missing preset exits 2"
elif [ "$(wc -l <"$TMP/np.err")" -eq 1 ] && grep -q "no-such-preset.yaml" "$TMP/np.err"; then
	echo "ok - tui: a missing preset exits 2 with one line naming it"
else
	failed=$((failed + 1)); echo "not ok - tui: a missing preset exits 2 with one line naming it"
	sed 's/^/#   /' "$TMP/np.err"
fi
# Ctrl-S saves through fs_preset_save a preset that `run` accepts and
# that gives the edited firing
cat >"$TMP/save.keys" <<KEYS
F2
Right
Enter
Ctrl-U
text:1.6
Enter
Ctrl-S
Ctrl-U
text:$TMP/saved.yaml
Enter
KEYS
"$FS" tui presets/kroeger-ch7.yaml --keys "$TMP/save.keys" --dump "$TMP/save.txt" 2>"$TMP/save.err"
want=$("$FS" run presets/kroeger-ch7.yaml --set vehicle.masses.M1.m=1.6 --json - 2>/dev/null | grep '"x0_pp"')
got=$("$FS" run "$TMP/saved.yaml" --json - 2>"$TMP/saved.err" | grep '"x0_pp"')
if grep -q "saved $TMP/saved.yaml" "$TMP/save.txt" && [ -n "$got" ] && [ "$got" = "$want" ]; then
	echo "ok - tui: Ctrl-S saves a preset that run reads back to the edited firing"
else
	failed=$((failed + 1))
	echo "not ok - tui: Ctrl-S saves a preset that run reads back to the edited firing"
	echo "#   want '$want' got '$got'"
	tail -3 "$TMP/save.txt" | sed 's/^/#   | /'
	sed 's/^/#   /' "$TMP/save.err" "$TMP/saved.err"
fi
exit $((failed > 0))
