#!/bin/sh
# cli_run.sh: `whirl run` on scenes, good and bad: exit status, the one-line
# message FILE:LINE: key: why, and no output file on failure.
. tests/lib_cli.sh

expect "default linear scene" 0 $BIN run scenes/default-linear.ini -o "$TMPD/d.h5"
[ -s "$TMPD/d.h5" ] && ok "output written" || bad "output written" "missing"
grep_out "TSV header" '^Sp	Fz	Tz	Txy	delta	dtheta$'
grep_err "log on stderr" '^output='
# the run agrees with `whirl linear` at the scene's Sp
sp=$(sed -n 2p "$OUT" | cut -f1)
fz=$(sed -n 2p "$OUT" | cut -f2)
expect "linear at the scene's Sp" 0 $BIN linear --sp "$sp" --slenderness "$(awk 'BEGIN { printf "%.17g", 0.05 / 435e-6 }')"
fz2=$(sed -n 2p "$OUT" | cut -f2)
awk -v a="$fz" -v b="$fz2" 'BEGIN { d = (a - b) / b; exit !(d < 1e-9 && d > -1e-9) }' && ok "run = linear" || bad "run = linear" "$fz vs $fz2"

for f in scenes/*.ini; do
  expect "scene $f runs" 0 $BIN run "$f" --no-output
done

expect "--set override" 0 $BIN run scenes/default-linear.ini --set drive.rpm=2 --no-output
sp2=$(sed -n 2p "$OUT" | cut -f1)
awk -v a="$sp" -v b="$sp2" 'BEGIN { d = b / a - 2; exit !(d < 1e-9 && d > -1e-9) }' && ok "rpm doubles Sp" || bad "rpm doubles Sp" "$sp $sp2"

# bad scenes: exit 2, FILE:LINE: key: why, nothing written
bad_scene() { # name, sed expression applied to default-linear.ini, regex for stderr
  sed "$2" scenes/default-linear.ini >"$TMPD/bad.ini"
  expect "$1: exit 2" 2 $BIN run "$TMPD/bad.ini" -o "$TMPD/bad.h5"
  grep_err "$1: message" "$3"
  [ "$(wc -l <"$ERR")" -eq 1 ] && ok "$1: one line" || bad "$1: one line" "$(cat "$ERR")"
  [ -z "$(ls "$TMPD" | grep bad.h5)" ] && ok "$1: no output" || bad "$1: no output" "$(ls "$TMPD")"
}
bad_scene "typo in a key" 's/^length = /lenght = /' "bad.ini:[0-9]+: rod.lenght: unknown key"
bad_scene "negative length" 's/^length = 0.05/length = -0.05/' "bad.ini:[0-9]+: rod.length: "
bad_scene "NaN" 's/^viscosity = 1.0/viscosity = nan/' "bad.ini:[0-9]+: fluid.viscosity: "
bad_scene "unknown section" 's/^\[fluid\]/[fluids]/' "bad.ini:[0-9]+: \[fluids\]: unknown section"
bad_scene "missing required key" '/^radius/d' "bad.ini:[0-9]+: rod.radius: required key missing"
bad_scene "psi out of range" 's/^psi = 15/psi = 95/' "bad.ini:[0-9]+: drive.psi: "
bad_scene "two rates" 's/^rpm = 1/rpm = 1\nomega = 0.3/' "bad.ini:[0-9]+: drive.(omega|rpm): "
bad_scene "radius above length" 's/^radius = 435e-6/radius = 0.07/' "bad.ini:[0-9]+: rod.radius: "
bad_scene "schedule not increasing" 's/^rpm = 1/rpm = 1\nschedule = 0:0, 5:1, 5:0.5/' "bad.ini:[0-9]+: drive.schedule: times must increase"

# actuation B: the torque keys and their combinations
expect "torque mode needs the rod" 2 $BIN run scenes/rampB-0mm.ini --set numerics.model=linear --no-output
grep_err "names drive.mode" 'drive.mode: .axial_torque. needs numerics.model = rod'
expect "two torques" 2 $BIN run scenes/rampB-0mm.ini --set drive.torque=1e-8 --no-output
grep_err "names the torque" 'give only one of drive.torque, drive.tz'
expect "torque without its mode" 2 $BIN run scenes/default-linear.ini --set drive.tz=0.1 --no-output
grep_err "torque needs the mode" 'drive.tz: needs drive.mode = axial_torque'
expect "transverse torques need a rate" 2 $BIN run scenes/rampB-0mm.ini --set drive.mode=transverse_torque --no-output
grep_err "names the rate" "drive.rpm: required key missing"
expect "transverse torques with a tilt" 2 $BIN run scenes/rampB-0mm.ini --set drive.mode=transverse_torque --set drive.sp=10 --no-output
grep_err "names drive.psi" 'drive.psi: not with drive.mode = transverse_torque'

# actuation A: from its steady state (a fixed point: it stays, to the solver's
# tolerance, although unstable), and from rest to a stable large-tilt state
expect "actuation A from steady" 0 $BIN run scenes/actA-sp10.ini -o "$TMPD/a.h5" --set drive.start=steady --set numerics.t_end=3000
expect "actuation A from rest, T 3" 0 $BIN run scenes/actA-sp10.ini -o "$TMPD/a3.h5" --set numerics.t_end=30000 \
  --set drive.txy=3 --set numerics.steady_tol=1e-7 --set numerics.rtol=1e-9
grep -q '^steady=1' "$ERR" && ok "the run from rest at T 3 becomes steady" || bad "T 3 steady" "$(cat "$ERR")"
/usr/bin/python3 - "$TMPD/a.h5" "$TMPD/a3.h5" <<'PY' && ok "actuation A files: tilt and amplitude series; steady start stays" || bad "actuation A files" "layout or values"
import sys, h5py, numpy as np
a, b = h5py.File(sys.argv[1], "r"), h5py.File(sys.argv[2], "r")
s = a["series"]
assert s["torque"].shape == s["tilt"].shape == s["time"].shape
assert np.all(s["torque"][:] == 0.65)
# the fixed point stays: perturbed only by IDA's local errors (rtol 1e-7)
assert np.ptp(s["tilt"][:]) < 1e-6 and abs(np.degrees(s["tilt"][0]) - 14.0) < 0.5
# the large-tilt state: the same tilt from any start (50 deg at N 50, L/a 115)
t = b["series/tilt"][:]
assert abs(t[-1] - t[-2]) < 1e-6 and 45 < np.degrees(t[-1]) < 55
PY
expect "torque run until steady" 0 $BIN run scenes/rampB-0mm.ini --no-output --set drive.schedule=0:0.6 --set numerics.steady_tol=1e-6
grep -q '^steady=1' "$ERR" && ok "a torque-driven run stops once steady" || bad "torque steady" "$(cat "$ERR")"
expect "torque ramp run" 0 $BIN run scenes/rampB-0mm.ini -o "$TMPD/ramp.h5" --set numerics.t_end=4000 --set output.interval=200
/usr/bin/python3 - "$TMPD/ramp.h5" <<'PY' && ok "ramp file has the applied torque and the rate" || bad "ramp file" "layout"
import sys, h5py
f = h5py.File(sys.argv[1], "r")
s = f["series"]
assert s["torque"].shape == s["time"].shape == s["clamp_rate"].shape
assert abs(s["torque"][0] - 0.47 * 0.17) < 1e-12 and s["clamp_rate"][-1] > 0
PY

expect "bad --set" 2 $BIN run scenes/default-linear.ini --set rod.length=-1 -o "$TMPD/bad.h5"
grep_err "bad --set names it" '^--set:1: rod.length: '
expect "malformed --set" 2 $BIN run scenes/default-linear.ini --set rodlength -o "$TMPD/bad.h5"
[ ! -e "$TMPD/bad.h5" ] && ok "no output after bad --set" || bad "no output after bad --set" "exists"
expect "missing scene" 2 $BIN run "$TMPD/none.ini"
grep_err "names the file" 'none.ini'
expect "no scene" 2 $BIN run
expect "run help" 0 $BIN run --help
grep_out "help lists --set" '--set SECTION.KEY=VALUE'
# an output that cannot be created is bad input, refused before computing (issue 9)
expect "unwritable output" 2 $BIN run scenes/default-linear.ini -o "$TMPD/nodir/x.h5"
finish
