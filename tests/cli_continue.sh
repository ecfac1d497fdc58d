#!/bin/sh
# cli_continue.sh: the contract of `whirl continue`: columns, folds, the
# linear counterpart, errors.
. tests/lib_cli.sh

expect "continue" 0 $BIN continue --psi 15 --slenderness 100 --eccentricity 0 --segments 60 --no-twist
if [ "$(table | head -n 1)" = "$(printf 'Sp\tFz\tTz\tTxy\tdelta\tdtheta\tstable')" ]; then ok "continue header"; else bad "continue header" "$(table | head -n 1)"; fi
table | awk -F'\t' 'NR > 1 && (NF != 7 || ($7 != 0 && $7 != 1)) { exit 1 }' && ok "seven columns, stable 0 or 1" || bad "columns" "bad row"
table | awk -F'\t' 'NR > 2 && $1 < p { exit 1 } { p = $1 }' && ok "Sp increases along the branch" || bad "Sp order" "not increasing"
table | awk -F'\t' 'NR > 1 { print $1 }' | head -n 1 | grep -q '^0.1$' && ok "starts at Sp 0.1" || bad "start" "$(table | sed -n 2p)"
tail -n 1 "$OUT" | cut -f1 | grep -q '^10000$' && ok "ends at Sp 1e4" || bad "end" "$(tail -n 1 "$OUT")"
grep_err "statistics" '^folds=2$'
expect "folds only" 0 $BIN continue --psi 1 --segments 100 --no-twist --folds
table >"$TMPD/rod"
[ "$(table | wc -l)" -eq 3 ] && ok "two folds" || bad "two folds" "$(cat "$OUT")"
expect "linear folds" 0 $BIN continue --psi 1 --linear --folds
table | paste "$TMPD/rod" - | awk -F'\t' 'NR > 1 { for (i = 1; i <= 3; i++) { d = $i / $(i + 7) - 1; if (d > 1e-2 || d < -1e-2) exit 1 } }' \
  && ok "psi 1: rod folds within 1 % of the linear ones" || bad "rod vs linear folds" "$(table | paste "$TMPD/rod" -)"
expect "linear branch" 0 $BIN continue --linear --sp 1:1e3
table | awk -F'\t' 'NR > 1 && $1 > 20 && $1 < 60 && $7 == 1 { exit 1 }' && ok "linear: unstable between the folds" || bad "linear stable flag" "stable between folds"
expect "continue with twist" 0 $BIN continue --psi 15 --segments 40 --sp 1:1e3 --folds
expect "continue help" 0 $BIN continue --help
for o in --psi --slenderness --drag-ratio --eccentricity --sp --segments --no-twist --linear --folds; do
  grep -q -- "^  $o" "$OUT" || bad "continue help lists $o" "missing"
done
expect "bad range" 2 $BIN continue --sp 10:1
expect "count not allowed" 2 $BIN continue --sp 1:10:5
expect "bad segments" 2 $BIN continue --segments 1
finish
