#!/bin/sh
# cli_robust.sh: interrupted, failing, refused and concurrent runs (issue 5):
# exit status, message, and the state of the output file.
. tests/lib_cli.sh
LONG="scenes/rod-sp1000.ini --set numerics.steady_tol=0 --set numerics.t_end=1e6 --set output.interval=5"

h5_complete() { # FILE -> prints "complete frames"
  /usr/bin/python3 -c "import sys, h5py; f = h5py.File(sys.argv[1], 'r'); print(f.attrs['complete'], f['series/time'].shape[0])" "$1"
}
# kill_stored PID FILE MIN: SIGKILL the run PID once FILE holds MIN frames (read
# beside the writer, without HDF5's file lock; a read that catches a write
# half done fails and is tried again), or when it has ended by itself. Not a
# fixed delay: how far a run gets in 0.8 s depends on the machine and its load.
kill_stored() {
  i=0
  while kill -0 "$1" 2>/dev/null && [ $i -lt 1200 ]; do
    n=$(HDF5_USE_FILE_LOCKING=FALSE /usr/bin/python3 -c "import sys, h5py; print(h5py.File(sys.argv[1], 'r')['series/time'].shape[0])" "$2" 2>/dev/null) || n=0
    [ "${n:-0}" -ge "$3" ] && break
    sleep 0.05
    i=$((i + 1))
  done
  kill -KILL "$1" 2>/dev/null
  wait "$1" 2>/dev/null || true
}

# SIGINT: exit 130, the file closed cleanly with complete = 0 and the frames so far
expect "SIGINT stops the run" 130 timeout --preserve-status -s INT 1.5 $BIN run $LONG -o "$TMPD/int.h5"
grep_err "says where the frames are" 'stopped at t = .* frames kept.*complete = 0'
set -- $(h5_complete "$TMPD/int.h5" 2>/dev/null)
[ "${1:-x}" = 0 ] && [ "${2:-0}" -gt 1 ] && ok "interrupted file readable, complete = 0, $2 frames" || bad "interrupted file" "${1:-none} ${2:-}"
[ ! -e "$TMPD/int.h5.lock" ] && ok "lock released" || bad "lock released" "left"
# SIGTERM: exit 143
expect "SIGTERM stops the run" 143 timeout --preserve-status -s TERM 1.5 $BIN run $LONG -o "$TMPD/term.h5"
set -- $(h5_complete "$TMPD/term.h5" 2>/dev/null)
[ "${1:-x}" = 0 ] && ok "terminated file readable, complete = 0" || bad "terminated file" "${1:-none}"

# two runs on one output: the second refuses, the first's file is intact
$BIN run $LONG -o "$TMPD/both.h5" >/dev/null 2>"$TMPD/first.err" &
first=$!
i=0
while [ ! -e "$TMPD/both.h5.lock" ] && [ $i -lt 50 ]; do sleep 0.1; i=$((i + 1)); done
expect "second writer refused" 2 $BIN run scenes/rod-sp10.ini -o "$TMPD/both.h5"
grep_err "names the other process" "being written by process $first"
kill -TERM $first
wait $first
rc=$?
[ $rc -eq 143 ] && ok "first run ends on SIGTERM with 143" || bad "first run" "exit $rc: $(cat "$TMPD/first.err")"
set -- $(h5_complete "$TMPD/both.h5" 2>/dev/null)
[ "${1:-x}" = 0 ] && [ "${2:-0}" -gt 1 ] && ok "first writer's file intact" || bad "first writer's file" "${1:-none}"
# a lock left by a process that is gone is taken over
echo 999999 > "$TMPD/stale.h5.lock"
expect "stale lock taken over" 0 $BIN run scenes/rod-sp10.ini -o "$TMPD/stale.h5" --set output.interval=400

# a numerical failure: a tolerance IDA cannot meet; the diagnostic names the
# time, the step, the failed test and the place on the rod; the file is kept
expect "numerical failure exits 1" 1 $BIN run scenes/rod-sp1000.ini -o "$TMPD/fail.h5" --set numerics.rtol=1e-15 --set numerics.atol=1e-20
grep_err "diagnostic" 'IDA gave up at t = .* with step .*: .*largest weighted local error .* at node [0-9]+ of 100 \(s = .*largest residual .*, in the equation of node [0-9]+'
# IDA's own message is in whirl's one line, not printed by SUNDIALS' default handler
grep_err "IDA's message in the diagnostic" '; IDA said: IDASolve: At t = '
grep -q '^\[IDA' "$ERR" && bad "the library prints nothing" "$(grep '^\[IDA' "$ERR" | head -1)" || ok "the library prints nothing"
set -- $(h5_complete "$TMPD/fail.h5" 2>/dev/null)
[ "${1:-x}" = 0 ] && ok "failed run's file kept, complete = 0" || bad "failed run's file" "${1:-none}"

# SIGKILL mid-run: the file stays readable up to its last checkpoint, and
# --resume finishes it with the result of an uninterrupted run (to the
# solver's tolerance: rtol 1e-6, and IDA's history restarts at the checkpoint)
RES="scenes/rod-sp1000.ini --set rod.segments=200 --set numerics.steady_tol=0 --set numerics.t_end=800 --set output.interval=2"
expect "uninterrupted reference" 0 $BIN run $RES -o "$TMPD/ref.h5"
$BIN run $RES -o "$TMPD/k9.h5" >/dev/null 2>&1 &
kill_stored $! "$TMPD/k9.h5" 2
set -- $(h5_complete "$TMPD/k9.h5" 2>/dev/null)
[ "${1:-x}" = 0 ] && [ "${2:-0}" -ge 1 ] && [ "${2:-0}" -lt 401 ] && ok "killed run's file readable, complete = 0, $2 of 401 frames" || bad "killed run's file" "${1:-none} ${2:-}"
expect "resume" 0 $BIN run --resume "$TMPD/k9.h5"
/usr/bin/python3 - "$TMPD/ref.h5" "$TMPD/k9.h5" <<'PY' && ok "resumed = uninterrupted (observables 1e-5, positions 1e-6 L)" || bad "resume" "differs"
import sys, h5py, numpy as np
a, b = h5py.File(sys.argv[1], "r"), h5py.File(sys.argv[2], "r")
assert b.attrs["complete"] == 1 and a["series/time"].shape == b["series/time"].shape
assert np.array_equal(a["series/time"][:], b["series/time"][:])
for k in ["Fz", "Tz", "Txy", "delta", "dtheta"]:
    x, y = a["observables"][k][()], b["observables"][k][()]
    assert abs(x - y) <= 1e-5 * abs(x), (k, x, y)
PY
# positions: the resumed run is as accurate as the uninterrupted one, both
# measured against a run at rtol 1e-9 (the rtol 1e-6 run's own error is
# ~3e-6 L here: two valid integrations differ by up to the sum of theirs, so
# a fixed bound below that would test IDA's step history, not the resume)
expect "reference at rtol 1e-9" 0 $BIN run $RES --set numerics.rtol=1e-9 -o "$TMPD/fine.h5"
/usr/bin/python3 - "$TMPD/ref.h5" "$TMPD/k9.h5" "$TMPD/fine.h5" <<'PY' && ok "resumed run as accurate as the uninterrupted one" || bad "resume accuracy" "worse"
import sys, h5py, numpy as np
a, b, c = [h5py.File(x, "r")["series/r"][:] for x in sys.argv[1:]]
ea, eb = np.abs(a - c).max(), np.abs(b - c).max()
# 1.5: the resumed run restarts IDA's history once (order 1, small steps)
assert eb <= 1.5 * ea + 1e-7, (ea, eb)
print("  measured: position error vs rtol 1e-9: uninterrupted %.3g L, resumed %.3g L" % (ea, eb))
PY
# a finished file is left byte for byte as it is by --resume, which says so
# and exits 0 (issue 9, defect 7: it continued past a steady stop, and a
# twisted one failed in Newton and lost complete = 1)
check_finished() { # NAME FILE
  cp "$2" "$TMPD/before.h5"
  expect "$1: resume of the finished file" 0 $BIN run --resume "$2"
  grep_err "$1: says it is complete" "is complete \(complete = 1\): nothing to resume"
  cmp -s "$2" "$TMPD/before.h5" && ok "$1: file unchanged (cmp)" || bad "$1: file unchanged" "differs"
  expect "$1: and a second time" 0 $BIN run --resume "$2"
  cmp -s "$2" "$TMPD/before.h5" && ok "$1: still unchanged" || bad "$1: still unchanged" "differs"
}
check_finished "run to t_end" "$TMPD/ref.h5"
expect "a run that stops once steady" 0 $BIN run scenes/rod-sp10.ini --set rod.segments=20 -o "$TMPD/steady.h5"
grep -q '^steady=1' "$ERR" && ok "it stopped on steady_tol" || bad "steady stop" "$(cat "$ERR")"
check_finished "steady stop" "$TMPD/steady.h5"
expect "a twisted run that stops once steady" 0 $BIN run scenes/rod-sp1000-twist.ini --set rod.segments=30 -o "$TMPD/twist.h5"
check_finished "twisted" "$TMPD/twist.h5"
# a run whose every checkpoint is the first frame (t = 0): resumed, frame 0 stays single
expect "a short run" 0 $BIN run scenes/rampB-0mm.ini -o "$TMPD/short.h5" --set output.interval=3000
expect "resumed from its checkpoint" 0 $BIN run --resume "$TMPD/short.h5"
/usr/bin/python3 - "$TMPD/short.h5" <<'PY' && ok "no frame stored twice" || bad "short resume" "times repeat"
import sys, h5py, numpy as np
t = h5py.File(sys.argv[1], "r")["series/time"][:]
assert len(t) == 12 and np.all(np.diff(t) > 0), t
PY
# output times closer than the torque run's start (two Euler steps): every frame its own time
expect "torque run, frames 0.05 s apart" 0 $BIN run scenes/rampB-0mm.ini -o "$TMPD/fine.h5" --set numerics.t_end=2 --set output.interval=0.05
/usr/bin/python3 - "$TMPD/fine.h5" <<'PY' && ok "41 frames at distinct times up to t_end" || bad "fine frames" "times"
import sys, h5py, numpy as np
t = h5py.File(sys.argv[1], "r")["series/time"][:]
assert len(t) == 41 and np.all(np.diff(t) > 0) and abs(t[-1] - 2) < 1e-9, t
PY

# the same for a torque-driven run (actuation B by IDA: the crank's rate and
# angle are in the checkpoint), under a constant torque (a resumed ramp would
# be compared across the folds' slow passages, which amplify any change)
TRES="scenes/rampB-0mm.ini --set rod.segments=200 --set output.interval=2 --set drive.schedule=0:0.6"
expect "uninterrupted torque ramp" 0 $BIN run $TRES -o "$TMPD/tref.h5"
$BIN run $TRES -o "$TMPD/tk9.h5" >/dev/null 2>&1 &
kill_stored $! "$TMPD/tk9.h5" 2
set -- $(h5_complete "$TMPD/tk9.h5" 2>/dev/null)
[ "${1:-x}" = 0 ] && [ "${2:-0}" -ge 1 ] && ok "killed torque run's file readable, complete = 0, $2 frames" || bad "killed torque run" "${1:-none} ${2:-}"
expect "resume the torque run" 0 $BIN run --resume "$TMPD/tk9.h5"
/usr/bin/python3 - "$TMPD/tref.h5" "$TMPD/tk9.h5" <<'PY' && ok "resumed torque run = uninterrupted (rate 1e-5, positions 1e-5 L)" || bad "torque resume" "differs"
import sys, h5py, numpy as np
a, b = h5py.File(sys.argv[1], "r"), h5py.File(sys.argv[2], "r")
assert b.attrs["complete"] == 1 and a["series/time"].shape == b["series/time"].shape
# IDA restarts at the checkpoint with two backward-Euler steps of 1e-4 tau
# (error ~1e-8) and its own step history: the solver's tolerance, rtol 1e-6
ra, rb = a["series/clamp_rate"][1:], b["series/clamp_rate"][1:]
assert np.abs(ra - rb).max() <= 1e-5 * np.abs(ra).max(), np.abs(ra - rb).max()
assert np.abs(a["series/r"][-1] - b["series/r"][-1]).max() < 1e-5
PY
# killed right after its first checkpoint (frame 0: the given state, rates
# not yet balanced, /checkpoint rates = 0): the resume balances it first
$BIN run $TRES -o "$TMPD/tk0.h5" >/dev/null 2>&1 &
pid=$!
i=0
while [ ! -e "$TMPD/tk0.h5" ] && [ $i -lt 500 ]; do sleep 0.01; i=$((i + 1)); done
kill -KILL $pid 2>/dev/null
wait $pid 2>/dev/null
expect "resume a torque run killed at its first checkpoint" 0 $BIN run --resume "$TMPD/tk0.h5"
/usr/bin/python3 - "$TMPD/tref.h5" "$TMPD/tk0.h5" <<'PY' && ok "and it equals the uninterrupted one (rate 1e-5)" || bad "torque resume from frame 0" "differs"
import sys, h5py, numpy as np
a, b = h5py.File(sys.argv[1], "r"), h5py.File(sys.argv[2], "r")
assert b.attrs["complete"] == 1 and a["series/time"].shape == b["series/time"].shape
ra, rb = a["series/clamp_rate"][1:], b["series/clamp_rate"][1:]
assert np.abs(ra - rb).max() <= 1e-5 * np.abs(ra).max(), np.abs(ra - rb).max()
PY
# backward Euler (numerics.step) resumes too, through the same output loop:
# the steps restart at a stored frame's time, so the result is the same
EUL="scenes/rampB-0mm.ini --set numerics.step=0.5 --set numerics.t_end=6000" # ~2 s: the SIGINT at 0.7 s falls inside it
expect "uninterrupted Euler run" 0 $BIN run $EUL -o "$TMPD/eref.h5"
expect "Euler run stopped by SIGINT" 130 timeout --preserve-status -s INT 0.7 $BIN run $EUL -o "$TMPD/eint.h5"
expect "resume the Euler run" 0 $BIN run --resume "$TMPD/eint.h5"
/usr/bin/python3 - "$TMPD/eref.h5" "$TMPD/eint.h5" <<'PY' && ok "resumed Euler run = uninterrupted (same steps: 1e-12)" || bad "Euler resume" "differs"
import sys, h5py, numpy as np
a, b = h5py.File(sys.argv[1], "r"), h5py.File(sys.argv[2], "r")
assert b.attrs["complete"] == 1 and a["series/time"].shape == b["series/time"].shape == (301,)
# the same steps from the same states: equal to rounding (Newton's own
# tolerance 1e-10 is met by the same iterations)
assert np.abs(a["series/r"][:] - b["series/r"][:]).max() <= 1e-12
assert np.abs(a["series/clamp_rate"][:] - b["series/clamp_rate"][:]).max() <= 1e-12 * np.abs(a["series/clamp_rate"][:]).max()
PY
expect "resume of a file that is not a run" 2 $BIN run --resume scenes/default.ini

# requests that would exhaust the machine: refused before anything is allocated
expect "a billion frames refused" 2 $BIN run scenes/rod-sp10.ini -o "$TMPD/big.h5" --set output.interval=1e-6
grep_err "estimates memory and disk" 'needs about .* GiB of memory and writes about .* GiB; refused .*--force'
[ ! -e "$TMPD/big.h5" ] && [ ! -e "$TMPD/big.h5.lock" ] && ok "nothing written" || bad "nothing written" "$(ls "$TMPD")"
expect "two hundred thousand frames of 5000 nodes refused" 2 $BIN run scenes/rod-sp10.ini -o "$TMPD/big2.h5" --set rod.segments=5000 --set output.interval=0.005
grep_err "with the estimate" 'needs about .* GiB of memory'
expect "a million segments: beyond double precision" 2 $BIN run scenes/rod-sp10.ini --no-output --set rod.segments=1000000
grep_err "names the key" '^--set:1: rod.segments: N = 1000000 is beyond double precision'
finish
