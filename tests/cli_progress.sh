#!/bin/sh
# cli_progress.sh: `whirl run`'s progress on stderr: key=value lines when
# stderr is a file, the first frame's, then at most one every 2 s of wall
# time, and the last frame's; the ETA says when steady_tol may end the run
# sooner; a warning up front when the run will need very many steps.
. tests/lib_cli.sh

now() { date +%s.%N; }
line='^progress=[0-9.]+ t=[0-9.e+-]+ wall_s=[0-9.e+-]+ eta_s=([0-9.e+-]+|\?)( \(sooner if steady\))?$'

# ~600 frames over ~1-3 s (13843 IDA steps at Sp 1000, N 100; the machine's
# load sets the time): the old progress printed a line at every tenth (11)
t0=$(now)
expect "run with 601 frames" 0 $BIN run scenes/rod-sp1000.ini --no-output --set numerics.steady_tol=0 \
  --set numerics.t_end=3000 --set output.interval=5
t1=$(now)
grep '^progress=' "$ERR" >"$TMPD/p"
n=$(wc -l <"$TMPD/p")
if grep -Evq "$line" "$TMPD/p"; then bad "progress lines are key=value" "$(grep -Ev "$line" "$TMPD/p" | head -n 2)"; else ok "progress lines are key=value ($n)"; fi
head -n 1 "$TMPD/p" | grep -q '^progress=0.000 t=0 .* eta_s=?$' && ok "the first: at t = 0, no ETA yet" || bad "first line" "$(head -n 1 "$TMPD/p")"
tail -n 1 "$TMPD/p" | grep -q '^progress=1.000 t=3000 .*eta_s=0$' && ok "the last: at t_end" || bad "last line" "$(tail -n 1 "$TMPD/p")"
grep -q 'sooner if steady' "$TMPD/p" && bad "no steady_tol: no 'sooner'" "$(head -n 1 "$TMPD/p")" || ok "no steady_tol, no 'sooner if steady'"
# at most one line per 2 s of the run's wall time, plus the first and the
# last: wall time measured outside the program (>= the program's own), and
# one line more of slack for a clock read between frames; no lower bound on
# the time, only on the count (first and last)
awk -v a="$t0" -v b="$t1" -v n="$n" 'BEGIN { w = b - a; exit !(n >= 2 && n <= w / 2 + 3) }' \
  && ok "$n lines in $(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f", b - a }') s: at most one per 2 s, the first and last" \
  || bad "progress rate" "$n lines in $(awk -v a="$t0" -v b="$t1" 'BEGIN { print b - a }') s"
# the wall times printed increase, lines at least 2 s apart but the last (1.98:
# wall_s is printed to 3 digits, 0.0016 and 2.00 for a 2.0 s gap)
awk '{ sub(/.*wall_s=/, ""); sub(/ .*/, ""); w[NR] = $0 + 0 } END { for (i = 2; i < NR; i++) if (w[i] - w[i - 1] < 1.98) exit 1; exit !(w[NR] >= w[NR - 1]) }' "$TMPD/p" \
  && ok "lines 2 s of wall time apart" || bad "line spacing" "$(cat "$TMPD/p")"

# with steady_tol the ETA (to t_end) says the run may end sooner
expect "run with steady_tol" 0 $BIN run scenes/rod-sp10.ini --no-output --set numerics.t_end=100 --set output.interval=1
grep -q '^progress=.* (sooner if steady)$' "$ERR" && ok "steady_tol: ETA 'sooner if steady'" || bad "sooner" "$(grep progress "$ERR" | head -n 2)"
grep -q 'warning' "$ERR" && bad "no warning at Sp 10" "$(grep warning "$ERR")" || ok "no many-steps warning at Sp 10"

# Sp 2e4 over 3 tau (tau = 761 s for this filament): ~40 steps a period over
# Sp t_end/tau/(2 pi) = 9549 periods: 3.8e5 steps; the warning comes before
# the first step, then the run is stopped (SIGTERM to the process started here)
W=$TMPD/warn.err  # a file of its own: $ERR holds the last run's progress until the shell truncates it
: >"$W"
$BIN run scenes/rod-sp1000.ini --no-output --set drive.sp=2e4 --set numerics.t_end=2283 >"$OUT" 2>"$W" &
pid=$!
i=0
while [ $i -lt 300 ] && ! grep -q '^progress=' "$W"; do sleep 0.1; i=$((i + 1)); done
kill -TERM "$pid" 2>/dev/null
wait "$pid"; rc=$?
[ "$rc" -eq 143 ] && ok "the stopped run: exit 143 (SIGTERM)" || bad "stopped run" "exit $rc"
w=$(grep 'warning' "$W")
echo "$w" | grep -Eq '^whirl run: warning: this run needs about 3\.8e\+05 integrator steps \(an estimate: ~40 a period of the clamp, over its 9\.55e\+03 periods to t_end = 2283 s\); steady_tol may end it sooner$' \
  && ok "Sp 2e4: warning of ~3.8e5 steps, called an estimate" || bad "many-steps warning" "$w"
awk '/warning/ && !w { w = NR } /^progress=/ && !p { p = NR } END { exit !(w && (!p || w < p)) }' "$W" \
  && ok "the warning before the first progress line" || bad "warning order" "$(head -n 6 "$W")"
finish
