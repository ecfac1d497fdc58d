#!/bin/sh
# tests/cli_report.sh: `make report` in quick mode, one small section (6: the
# pin with twist), into a mktemp -d directory: the markdown carries a number
# with its bin/whirl command beside it; section 5's quick figure is a PNG.
. tests/lib_cli.sh
REPORT_QUICK=1 expect "report section 6 runs" 0 /usr/bin/python3 validation/make_report.py --whirl "$BIN" \
  --sections 6 --out "$TMPD/r/report.md" --cache "$TMPD/cache"
md=$TMPD/r/report.md
if grep -Eq '^\| `bin/whirl run scenes/actA-sp10.ini [^`]*` \| 2 \| ' "$md"; then ok "a refusal with its command"; else bad "a refusal with its command" "$(head -c 300 "$md")"; fi
if grep -Eq '^\| 10 \| 14\.[0-9]+ \|' "$md" && grep -q '`bin/whirl steady --actuation A --no-twist' "$md"; then
  ok "a number (the tilt at Sp 10) beside its command"; else bad "number beside command" "no tilt row at Sp 10"; fi
# the cache: a second run reuses every result (0 computed)
REPORT_QUICK=1 expect "report rerun" 0 /usr/bin/python3 validation/make_report.py --whirl "$BIN" \
  --sections 6 --out "$TMPD/r/report.md" --cache "$TMPD/cache"
grep_err_md() { if grep -q "$2" "$md"; then ok "$1"; else bad "$1" "report lacks $2"; fi; }
grep_err_md "second run served from the cache" " 0 whirl runs computed"
# a figure: section 1's Sp -> 0 check is cheap but its maps are not; section 3 quick draws one PNG
REPORT_QUICK=1 expect "report section 3 (quick)" 0 /usr/bin/python3 validation/make_report.py --whirl "$BIN" \
  --sections 3 --out "$TMPD/r/report.md" --cache "$TMPD/cache"
if [ -s "$TMPD/r/figures/report/s3_work_precision.png" ] && head -c 8 "$TMPD/r/figures/report/s3_work_precision.png" | grep -q PNG; then
  ok "PNG written"; else bad "PNG written" "no s3_work_precision.png"; fi
grep_err_md "figure linked" "figures/report/s3_work_precision.png"
finish
