#!/bin/sh
# cli_states.sh: psi = 0 (the twirling state), `whirl steady/continue -o`
# (docs/output.md "Steady states") and --accuracy.
. tests/lib_cli.sh

# --- psi = 0, E = 0: the straight filament spun about its own axis ---------
# Independent closed form: the straight rod along z turning at rate omega
# about its own axis feels only the spin drag zeta_r omega per length, so
# Tz = zeta_r omega L, i.e. Tz/T_e = zeta Sp with zeta = zeta_r/(eta_perp L^2)
# = (a/L)^2 (ln(L/a) + 1/2) (docs/conventions.md); nothing bends: delta = 0,
# Fz = Txy = dtheta = 0.  Tolerance 1e-10 relative: the state is exact in the
# discrete rod (no discretisation error for a straight rod), so only the
# Newton tolerance 1e-10 and the 12 printed digits remain.
expect "psi 0 with twist is accepted" 0 $BIN steady --psi 0 --slenderness 100 --sp 100:100:1
z=$(awk 'BEGIN { printf "%.17g", (log(100) + 0.5) / 1e4 }')
awk -F'\t' -v z="$z" 'NR == 2 { w = z * 100; d = ($3 - w) / w; if (d < -1e-10 || d > 1e-10 || $5 != 0 || $2 != 0 || $4 != 0 || $6 != 0) exit 1; n++ } END { if (n != 1) exit 1 }' "$OUT" \
  && ok "psi 0: Tz = zeta Sp, delta = 0" || bad "psi 0: Tz = zeta Sp" "$(cat "$OUT") (zeta Sp = $z*100)"
expect "psi 0 at other slenderness" 0 $BIN steady --psi 0 --slenderness 37 --sp 3:3000:3 --segments 20
z=$(awk 'BEGIN { printf "%.17g", (log(37) + 0.5) / (37 * 37) }')
awk -F'\t' -v z="$z" 'NR > 1 { w = z * $1; d = ($3 - w) / w; if (d < -1e-10 || d > 1e-10 || $5 != 0) exit 1; n++ } END { if (n != 3) exit 1 }' "$OUT" \
  && ok "psi 0: Tz = zeta Sp at L/a 37, three Sp" || bad "psi 0 at L/a 37" "$(cat "$OUT")"
expect "psi 0 linear" 0 $BIN linear --psi 0 --sp 10:10:1
[ "$(sed -n 2p "$OUT")" = "$(printf '10\t0\t0\t0\t0\t0')" ] && ok "psi 0 linear: zeros" || bad "psi 0 linear" "$(cat "$OUT")"
expect "psi 0 continue --linear" 0 $BIN continue --linear --psi 0 --sp 1:100
awk -F'\t' 'NR > 1 { if ($2 != 0 || $3 != 0 || $5 != 0) exit 1; n++ } END { if (n < 2) exit 1 }' "$OUT" \
  && ok "psi 0 continue --linear: zeros" || bad "psi 0 continue --linear" "$(head -3 "$OUT")"
expect "psi 0 without twist still refused" 2 $BIN steady --psi 0 --no-twist --sp 10:10:1
grep_err "psi 0 without twist: message" 'psi = 0 and E = 0 without twist'
# a scene with psi = 0 runs (rod with twist, rod without, linear)
for sc in rod-experiment-twist rod-experiment default-linear; do
  sed 's/^psi *=.*/psi = 0/' scenes/$sc.ini >"$TMPD/$sc.ini"
  expect "scene $sc with psi = 0 runs" 0 $BIN run "$TMPD/$sc.ini" -o "$TMPD/$sc.h5" --set numerics.t_end=40
done

finish
