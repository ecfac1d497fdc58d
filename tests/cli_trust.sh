#!/bin/sh
# cli_trust.sh: what whirl reads and where it writes (issue 9, defects 4, 5,
# 6, 11, 12, 13): inputs that are not regular files, outputs that are the
# input, a device, a FIFO, a socket, a directory or a link, a second writer,
# the temporary file of --resume, lenient values, unbounded --shape.
# Every special file is made here, in a mktemp -d directory; no real device
# is touched.  Each refusal is checked to leave the directory as it was.
. tests/lib_cli.sh
D=$TMPD/w
mkdir "$D"
cp scenes/rod-sp10.ini "$D/s.ini"
cp "$D/s.ini" "$TMPD/s.orig"
SHORT="--set numerics.t_end=20 --set output.interval=10"
# a hang must fail the test, not CI: every command that could block runs
# under this timeout (124 = timed out)
TO="timeout 20"

snap() { (cd "$D" && ls -lA --time-style=+%s%N) >"$TMPD/snap.$1"; }
unchanged() { # NAME: the directory is as at the last `snap before`, the scene intact
  snap after
  if cmp -s "$TMPD/snap.before" "$TMPD/snap.after" && cmp -s "$D/s.ini" "$TMPD/s.orig"; then ok "$1: nothing written"; else bad "$1: nothing written" "$(diff "$TMPD/snap.before" "$TMPD/snap.after" | tr '\n' ' ')"; fi
}
refused() { # NAME REGEX CMD...: exit 2, one line matching REGEX, nothing written
  n=$1; re=$2; shift 2
  snap before
  expect "$n" 2 "$@"
  grep_err "$n: says why" "$re"
  [ "$(wc -l <"$ERR")" -eq 1 ] || bad "$n: one line" "$(cat "$ERR")"
  unchanged "$n"
  cmp -s "$D/s.ini" "$TMPD/s.orig" || cp "$TMPD/s.orig" "$D/s.ini" # so one failure does not hide the next
}

# ---- special files of our own ---------------------------------------------
mkfifo "$D/fifo"
mknod "$D/null" c 1 3 && havedev=1 || havedev=0 # what /dev/null is, here
mknod "$D/zero" c 1 5 || havedev=0             # what /dev/zero is
mkdir "$D/dir"
/usr/bin/python3 -c "import socket, sys; socket.socket(socket.AF_UNIX).bind(sys.argv[1])" "$D/sock"
ln "$D/s.ini" "$D/hard.h5"
ln -s s.ini "$D/link.h5"
ln -s "$TMPD/elsewhere.h5" "$D/dangling.h5"

# ---- defect 11: scenes that are not regular files ---------------------------
refused "FIFO scene" 'fifo: not a regular file$' $TO $BIN run "$D/fifo" -o "$D/o.h5"
[ "$havedev" = 1 ] && refused "char device scene (our /dev/zero)" 'zero: not a regular file$' $TO $BIN run "$D/zero" -o "$D/o.h5"
refused "directory scene" 'dir: not a regular file$' $TO $BIN run "$D/dir" -o "$D/o.h5"
/usr/bin/python3 -c "import sys; open(sys.argv[1], 'w').write(' ' * 1048576 + '\n')" "$TMPD/big.ini" # 1 MiB + 1 byte
refused "scene above 1 MiB" 'big.ini: larger than 1 MiB$' $TO $BIN run "$TMPD/big.ini" -o "$D/o.h5"

# ---- defect 4: the output is the input, a device, a FIFO, ... --------------
for o in s.ini ./s.ini ../w/s.ini hard.h5; do
  refused "-o $o (the scene)" "^whirl run: -o .*$o: is the input file .*s.ini; refused" $TO $BIN run "$D/s.ini" -o "$D/$o" $SHORT
done
refused "-o a link to the scene, even with --force" 'is the input file' $TO $BIN run "$D/s.ini" -o "$D/link.h5" --force $SHORT
refused "-o a symbolic link" 'link.h5: is a symbolic link; refused \(--force' $TO $BIN run "$D/s.ini" -o "$D/link.h5" $SHORT
refused "-o a dangling link" 'dangling.h5: is a symbolic link' $TO $BIN run "$D/s.ini" -o "$D/dangling.h5" $SHORT
[ ! -e "$TMPD/elsewhere.h5" ] && ok "nothing written through the dangling link" || bad "dangling link" "written through"
refused "-o FIFO" 'fifo: is a FIFO; refused' $TO $BIN run "$D/s.ini" -o "$D/fifo" $SHORT
[ "$havedev" = 1 ] && refused "-o char device" 'null: is a character device; refused' $TO $BIN run "$D/s.ini" -o "$D/null" $SHORT
[ "$havedev" = 1 ] && { [ -c "$D/null" ] && ok "device node still a device" || bad "device node" "replaced"; }
refused "-o socket" 'sock: is a socket; refused' $TO $BIN run "$D/s.ini" -o "$D/sock" $SHORT
refused "-o directory" 'dir: is a directory; refused' $TO $BIN run "$D/s.ini" -o "$D/dir" $SHORT
refused "-o DIR/" 'names a directory' $TO $BIN run "$D/s.ini" -o "$D/dir/" $SHORT
# the XDMF file beside the output counts too: OUT.xmf of OUT.h5
cp "$D/s.ini" "$D/x.xmf"
refused "-o x.h5 whose x.xmf is the scene" 'x.h5: its XDMF file .*x.xmf: is the input file' $TO $BIN run "$D/x.xmf" -o "$D/x.h5" $SHORT
mkdir "$D/y.xmf"
refused "-o y.h5 whose y.xmf is a directory" 'y.h5: its XDMF file .*y.xmf: is a directory' $TO $BIN run "$D/s.ini" -o "$D/y.h5" $SHORT
# paths that cannot be created: bad input (2), before any computation
refused "-o in a missing directory" 'nodir/o.h5: the directory .*nodir does not exist' $TO $BIN run "$D/s.ini" -o "$D/nodir/o.h5" $SHORT
refused "-o under a regular file" 's.ini/o.h5: .*Not a directory' $TO $BIN run "$D/s.ini" -o "$D/s.ini/o.h5" $SHORT
refused "-o ''" "^whirl run: -o '': empty path$" $TO $BIN run "$D/s.ini" -o "" $SHORT
if [ "$(id -u)" != 0 ]; then # root writes anywhere: only then is a 0555 directory unwritable
  mkdir "$D/ro" && chmod 555 "$D/ro"
  refused "-o in an unwritable directory" 'ro/o.h5: the directory .*ro is not writable' $TO $BIN run "$D/s.ini" -o "$D/ro/o.h5" $SHORT
fi
# something in the place of the lock file is never waited on, read through or removed
mkfifo "$D/l.h5.lock"
refused "a FIFO where the lock goes" 'l.h5.lock is in the way of its lock file' $TO $BIN run "$D/s.ini" -o "$D/l.h5" $SHORT
cp "$D/s.ini" "$D/m.h5.lock"
refused "a scene where the lock goes" 'm.h5.lock is in the way of its lock file' $TO $BIN run "$D/s.ini" -o "$D/m.h5" $SHORT
cmp -s "$D/m.h5.lock" "$D/s.ini" && ok "that file kept" || bad "file in the lock's place" "changed"
# the same checks for linear --shape -o
refused "linear --shape -o the FIFO" 'fifo: is a FIFO' $TO $BIN linear --shape --sp 100 -o "$D/fifo"
[ "$havedev" = 1 ] && refused "linear --shape -o char device" 'null: is a character device' $TO $BIN linear --shape --sp 100 -o "$D/null"
refused "linear --shape -o a link" 'link.h5: is a symbolic link' $TO $BIN linear --shape --sp 100 -o "$D/link.h5"
refused "linear --shape -o directory" 'dir: is a directory' $TO $BIN linear --shape --sp 100 -o "$D/dir"
refused "linear --shape -o missing directory" 'does not exist' $TO $BIN linear --shape --sp 100 -o "$D/nodir/o.h5"
refused "linear --shape -o ''" "^whirl linear: -o '': empty path$" $TO $BIN linear --shape --sp 100 -o ""
# and for --resume: the file must exist and be a regular file (it was read first)
refused "--resume a FIFO" 'fifo: is a FIFO' $TO $BIN run --resume "$D/fifo"
[ "$havedev" = 1 ] && refused "--resume a device" 'null: is a character device' $TO $BIN run --resume "$D/null"
refused "--resume a directory" 'dir: is a directory' $TO $BIN run --resume "$D/dir"
refused "--resume a missing file" 'none.h5: no such file' $TO $BIN run --resume "$D/none.h5"
refused "--resume a link" 'link.h5: is a symbolic link' $TO $BIN run --resume "$D/link.h5"
# a regular output is written as before, and replaced by a second run
expect "a regular -o is written" 0 $TO $BIN run "$D/s.ini" -o "$D/ok.h5" $SHORT
[ -s "$D/ok.h5" ] && [ -s "$D/ok.xmf" ] && ok "ok.h5 and ok.xmf written" || bad "regular output" "$(ls "$D")"
ln -s ok.h5 "$D/okl.h5"
cp "$D/ok.h5" "$TMPD/ok.copy"
expect "--force accepts a link to a regular file" 0 $TO $BIN run "$D/s.ini" -o "$D/okl.h5" --force $SHORT
# the new file is renamed over the link itself: its target is left alone
[ -f "$D/okl.h5" ] && [ ! -L "$D/okl.h5" ] && cmp -s "$D/ok.h5" "$TMPD/ok.copy" && ok "the link replaced, its target kept" || bad "--force link" "$(ls -l "$D/okl.h5")"
cmp -s "$D/s.ini" "$TMPD/s.orig" && ok "scene intact after all" || bad "scene" "changed"

# ---- defect 5: a second writer of any command is refused --------------------
L="scenes/rod-sp1000.ini --set numerics.steady_tol=0 --set numerics.t_end=500 --set output.interval=5"
$BIN run $L -o "$D/both.h5" >/dev/null 2>"$TMPD/first.err" &
first=$!
i=0
while [ ! -e "$D/both.h5.lock" ] && [ $i -lt 100 ]; do sleep 0.05; i=$((i + 1)); done
if [ -e "$D/both.h5.lock" ]; then
  expect "linear --shape on a running run's output refused" 2 $TO $BIN linear --shape --sp 100 -o "$D/both.h5"
  grep_err "names the lock and its holder" "both.h5: being written by process $first \(lock file .*both.h5.lock\)"
  expect "a second run refused too" 2 $TO $BIN run scenes/rod-sp10.ini -o "$D/both.h5"
else
  bad "lock of the running run" "never appeared: $(cat "$TMPD/first.err")"
fi
wait $first
rc=$?
[ $rc -eq 0 ] && ok "the first run ends fine" || bad "first run" "exit $rc: $(tail -n 2 "$TMPD/first.err")"
/usr/bin/python3 -c "import sys, h5py; f = h5py.File(sys.argv[1], 'r'); assert f.attrs['complete'] == 1 and f['series/time'].shape[0] == 101, f['series/time'].shape" "$D/both.h5" \
  && ok "its file complete with all 101 frames" || bad "first run's file" "damaged"
[ ! -e "$D/both.h5.lock" ] && ok "lock released" || bad "lock" "left"
# a lock left by a dead linear --shape is taken over like a run's
echo 999999 >"$D/st.h5.lock"
expect "stale lock taken over by linear --shape" 0 $BIN linear --shape --sp 100 -o "$D/st.h5"
[ ! -e "$D/st.h5.lock" ] && [ -s "$D/st.h5" ] && ok "written, lock gone" || bad "stale lock" "$(ls "$D")"

# ---- defect 6: --resume writes no temporary file -----------------------------
# A link planted where the old code wrote /tmp/whirl-resume-PID.ini: in a
# private mount namespace whose /tmp is a directory of ours (the real /tmp
# is never touched), `exec` keeps the PID the link is named after.
timeout -s KILL 0.8 $BIN run scenes/rod-sp1000.ini --set rod.segments=200 --set numerics.steady_tol=0 --set numerics.t_end=400 --set output.interval=1 -o "$D/k9.h5" >/dev/null 2>&1
sleep 0.3
mkdir -p "$TMPD/faketmp/keep"
echo "precious" >"$TMPD/victim"
if unshare -m --propagation private true 2>/dev/null; then
  # $TMPD itself lives in /tmp: it is bound to /tmp/keep of the new /tmp
  # first (and the program copied there, in case it lives in /tmp too)
  cp "$BIN" "$TMPD/whirl"
  unshare -m --propagation private sh -c 'mount --bind "$1" "$1/faketmp/keep" && mount --rbind "$1/faketmp" /tmp || exit 99
    ln -s /tmp/keep/victim "/tmp/whirl-resume-$$.ini"; exec /tmp/keep/whirl run --resume /tmp/keep/w/k9.h5' sh \
    "$TMPD" >"$OUT" 2>"$ERR"
  rc=$?
  [ $rc -eq 0 ] && ok "resume runs" || bad "resume" "exit $rc: $(tail -n 2 "$ERR")"
  [ "$(cat "$TMPD/victim")" = precious ] && ok "the planted link's target untouched" || bad "planted link" "target overwritten: $(head -c 80 "$TMPD/victim")"
  [ "$(ls "$TMPD/faketmp" | grep -Evc '^(keep|whirl-resume-[0-9]*\.ini)$')" -eq 0 ] && ok "no file made in /tmp" || bad "/tmp" "$(ls "$TMPD/faketmp")"
elif command -v strace >/dev/null; then
  strace -f -e trace=open,openat,creat -o "$TMPD/trace" $BIN run --resume "$D/k9.h5" >/dev/null 2>&1
  grep -q '"/tmp/' "$TMPD/trace" && bad "resume opens nothing in /tmp" "$(grep '"/tmp/' "$TMPD/trace" | head -n 1)" || ok "resume opens nothing in /tmp"
else
  bad "resume temporary file" "neither unshare nor strace to check it"
fi

# ---- defect 12: lenient values, from a file and from --set ------------------
for bad_value in "rod.length=0x10" "rod.length=inf" "rod.length=nan" "rod.length=0.05abc" "rod.length=" "drive.schedule=" "drive.schedule=0:0, 10:1," "rod.segments=0x10"; do
  refused "--set $bad_value" "^--set:1: ${bad_value%%=*}: " $TO $BIN run "$D/s.ini" --set "$bad_value" -o "$D/o.h5"
done
refused "t_end = 1e-300" '^--set:1: numerics.t_end: 1e-300 s is shorter than the rounding unit of the solver.s clock, DBL_EPSILON tau' $TO $BIN run "$D/s.ini" --set numerics.t_end=1e-300 -o "$D/o.h5"
printf '[rod]\nlength = 0.05\nradius = 435e-6\n[fluid] junk\nviscosity = 1\n[drive]\nrpm = 1\n' >"$TMPD/junk.ini"
refused "[fluid] junk" 'junk.ini:4: \[fluid\]: text after the section header' $TO $BIN run "$TMPD/junk.ini" -o "$D/o.h5"
printf '\357\273\277\357\273\277[rod]\nlength = 0.05\n' >"$TMPD/bom.ini"
refused "two byte order marks" 'bom.ini:1: byte order mark not at the start' $TO $BIN run "$TMPD/bom.ini" -o "$D/o.h5"
printf '[rod]\nlength = 0.05\000 junk\n' >"$TMPD/nul.ini"
refused "text after a NUL byte" 'nul.ini:2: NUL byte' $TO $BIN run "$TMPD/nul.ini" -o "$D/o.h5"
# the command line: plain decimals only
for v in 0x10 inf nan -inf 1e999 15abc ""; do
  expect "--psi '$v' refused" 2 $BIN linear --psi "$v" --sp 10
done
expect "--sp hex refused" 2 $BIN linear --sp 0x1:10:3
grep_err "names MIN" "MIN '0x1' is not a plain decimal number"
expect "--frames hex refused" 2 $BIN linear --shape --sp 10 --frames 0x10

# ---- defect 13 (part): linear --shape is estimated before it allocates -------
refused "linear --shape of 1e11 points" 'needs about 2.2[0-9]*e\+03 GiB of memory .*refused \(limits 8 and 16 GiB' $TO $BIN linear --shape --sp 100 --frames 100000 --points 1000000 -o "$D/huge.h5"
refused "the same on stdout" 'needs about' $TO $BIN linear --shape --sp 100 --frames 100000 --points 1000000

# ---- small frictions (issue 12) ---------------------------------------------
expect "continue with a COUNT" 2 $BIN continue --sp 1:1e3:50
grep_err "names the COUNT" '^whirl continue: --sp: takes MIN:MAX without a COUNT'
expect "a scene from --set alone" 0 $BIN run --set rod.length=0.05 --set rod.radius=435e-6 --set fluid.viscosity=1 --set drive.rpm=1 -o "$D/setonly.h5"
[ -s "$D/setonly.h5" ] && ok "written" || bad "--set alone" "no file"
expect "--set alone needs -o" 2 $BIN run --set rod.length=0.05 --set rod.radius=435e-6 --set fluid.viscosity=1 --set drive.rpm=1
grep_err "says so" 'needs -o'
expect "--set drive.rpm over a scene's drive.sp" 0 $BIN run "$D/s.ini" --set drive.rpm=0.5 --set numerics.model=linear --no-output
table | awk -F'\t' 'NR == 2 { exit !($1 > 39 && $1 < 41) }' && ok "Sp from 0.5 rpm (39.8 at tau = 761 s)" || bad "rate replaced" "$(cat "$OUT")"
finish
