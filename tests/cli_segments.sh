#!/bin/sh
# cli_segments.sh: the limit on rod.segments for `whirl run` (issue 9, defect 8).
# Measured: runs start and integrate at N = 2000 .. 5800 and fail at t = 0 in
# IDA's Newton iteration at N = 6000 and 10000 (the residual's rounding floor,
# ~eps N^4); the limit is 5000 and the message says why.  The start at
# N = 2000 itself is tests/test_newton.c (consistent_rates_at_2000_segments).
. tests/lib_cli.sh

expect "5001 segments refused" 2 $BIN run scenes/rod-sp1000.ini -o "$TMPD/x.h5" --set rod.segments=5001
grep_err "names the key and the reason" '^--set:1: rod.segments: N = 5001 is beyond double precision for a run: the residual.s rounding floor .* at most 5000'
[ ! -e "$TMPD/x.h5" ] && ok "nothing written" || bad "nothing written" "$(ls "$TMPD")"
expect "10000 segments refused" 2 $BIN run scenes/rod-sp1000.ini -o "$TMPD/x.h5" --set rod.segments=10000
grep_err "the old limit too" 'N = 10000 is beyond'
finish
