#!/bin/sh
# cli_nonfinite.sh: no command prints or stores a non-finite number with
# exit 0 (issue 9, defect 10: `linear --sp 1e12:1e15:4` printed dtheta = -nan
# from Sp ~ 1e14, and --shape files held it).
. tests/lib_cli.sh

# finite() FILE: every field of every line after the header is a finite number
finite() { table "$1" | awk -F'\t' 'NR > 1 { for (i = 1; i <= NF; i++) if ($i !~ /^-?[0-9.]+(e[-+]?[0-9]+)?$/) { bad = 1 } } END { exit bad }'; }

expect "linear --sp 1e12:1e15:4" 0 $BIN linear --sp 1e12:1e15:4
finite "$OUT" && ok "all finite" || bad "all finite" "$(cat "$OUT")"
[ "$(table | wc -l)" -eq 5 ] && ok "four rows" || bad "four rows" "$(cat "$OUT")"
# dtheta against the semi-infinite asymptote (tests/test_linear.c derives it):
# psi = 15 deg, E = 0: dtheta = 3 pi/8 - cos(pi/8) Sp^(1/4) - pi/4; 1e-9: the
# 12 printed digits
table | awk -F'\t' 'NR > 1 { l = exp(log($1) / 4); pi = atan2(0, -1); want = pi / 8 - cos(pi / 8) * l
  if (!(($6 - want) ^ 2 <= (1e-9 * want) ^ 2)) { print "Sp " $1 ": dtheta " $6 " not " want; bad = 1 } } END { exit bad }' >"$TMPD/why" &&
  ok "dtheta on its asymptote" || bad "dtheta on its asymptote" "$(cat "$TMPD/why")"

expect "linear, larger Sp and eccentric" 0 $BIN linear --sp 1e15:1e300:30 --eccentricity 0.3 --psi 80
finite "$OUT" && ok "all finite up to Sp 1e300" || bad "all finite up to 1e300" "$(grep -i 'nan\|inf' "$OUT" | head -3)"

# a value that does overflow (Fz ~ E^2 Sp: 1e310) is refused: exit 1, the
# message names the column and the point, and the row is not printed
expect "overflowing Fz refused" 1 $BIN linear --sp 1e290:1e300:3 --eccentricity 1e5
grep_err "names column and point" '^whirl linear: Sp = 1e\+300: Fz = inf is not finite'
finite "$OUT" && ok "nothing non-finite printed" || bad "nothing non-finite printed" "$(cat "$OUT")"
[ "$(table | wc -l)" -eq 3 ] && ok "the finite rows before it" || bad "rows before" "$(cat "$OUT")"

# the shape file at Sp = 1e14: every stored number finite
expect "shape at Sp 1e14" 0 $BIN linear --shape --sp 1e14 --eccentricity 0.04 --points 201 --frames 4 -o "$TMPD/s.h5"
/usr/bin/python3 - "$TMPD/s.h5" <<'PY' && ok "shape file finite" || bad "shape file finite" "non-finite stored"
import sys, h5py, numpy as np
bad = []
def walk(name, o):
    if isinstance(o, h5py.Dataset) and o.dtype.kind == "f" and not np.all(np.isfinite(o[()])):
        bad.append(name)
with h5py.File(sys.argv[1], "r") as f:
    f.visititems(walk)
sys.exit(1 if bad else 0)
PY
expect "shape as TSV at Sp 1e300" 0 $BIN linear --shape --sp 1e300 --points 51 --frames 2
finite "$OUT" && ok "shape TSV finite" || bad "shape TSV finite" "$(grep -i 'nan\|inf' "$OUT" | head -3)"

finish
