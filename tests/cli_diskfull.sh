#!/bin/sh
# cli_diskfull.sh: rod runs whose output disk fills up (issue 9, defects 2
# and 3).  On a small tmpfs the run must stop at the first failed write with
# exit 1 and a message naming the file and "No space left on device" (no
# crash, no exit 139), and what it leaves under the final name must be
# consistent: every stored frame readable and not all zero, the checkpoint not
# past the stored frames, complete = 0; --resume with more room finishes it or
# refuses cleanly, and never marks bad data complete.
# Needs root and mount permission: without them it says "skip:" and counts
# nothing as passed.
. tests/lib_cli.sh
MNT=$TMPD/mnt
mkdir -p "$MNT"
trap 'umount "$MNT" 2>/dev/null; rm -rf "$TMPD"' EXIT INT TERM
if ! why=$(mount -t tmpfs -o size=600k tmpfs "$MNT" 2>&1); then
  echo "skip: cannot mount tmpfs: ${why:-mount failed}"
  echo "RESULT passed=0 failed=0"
  exit 0
fi
umount "$MNT"
LONG="scenes/rod-sp1000.ini --set numerics.steady_tol=0 --set numerics.t_end=1500 --set output.interval=2"

# check FILE: consistency of what a failed run left (prints a reason on failure)
consistent() {
  /usr/bin/python3 - "$1" <<'PY'
import sys, h5py, numpy as np
f = h5py.File(sys.argv[1], "r")
assert f.attrs["complete"] == 0, "complete is %r" % f.attrs["complete"]
s = f["series"]
n = s["time"].shape[0]
assert n >= 1, "no frames"
for k, d in s.items():           # every series has every stored frame
    assert d.shape[0] == n, (k, d.shape, n)
    d[...]                        # readable
r = s["r"][:]
zero = np.all(r.reshape(n, -1) == 0, axis=1)
assert not zero.any(), "%d of %d frames all zero" % (zero.sum(), n)
t = s["time"][:]
assert np.all(np.diff(t) > 0), "times not increasing"
ck = f["checkpoint"]
assert ck.attrs["frames"] <= n, ("checkpoint frames", ck.attrs["frames"], n)
tck = ck.attrs["t"] * s.attrs["tau"]
assert tck <= t[-1] * (1 + 1e-12), ("checkpoint past the frames", tck, t[-1])
assert np.any(np.abs(t - tck) <= 1e-9 * max(1, abs(tck))), "checkpoint not at a stored frame"
assert np.all(np.isfinite(ck["y"][:])) and np.all(np.isfinite(ck["yp"][:]))
print(n)
PY
}

for size in 2m 600k 200k 120k; do
  mount -t tmpfs -o size=$size tmpfs "$MNT" || { bad "mount $size" "failed"; continue; }
  expect "$size: full disk exits 1" 1 $BIN run $LONG -o "$MNT/o.h5"
  grep_err "$size: message names the file and the reason" "$MNT/o.h5.*No space left on device"
  if [ -e "$MNT/o.h5" ]; then
    if frames=$(consistent "$MNT/o.h5" 2>&1); then
      ok "$size: the file left is consistent ($frames frames stored, complete = 0)"
    else
      bad "$size: the file left is consistent" "$frames"
    fi
    # resume with room: on a bigger disk it finishes the run, complete = 1
    cp "$MNT/o.h5" "$TMPD/o.h5"
    expect "$size: resumed with room" 0 $BIN run --resume "$TMPD/o.h5"
    /usr/bin/python3 - "$TMPD/o.h5" <<'PY' && ok "$size: resumed file complete with 751 non-zero frames" || bad "$size: resumed file" "bad"
import sys, h5py, numpy as np
f = h5py.File(sys.argv[1], "r")
r = f["series/r"][:]
assert f.attrs["complete"] == 1 and r.shape[0] == 751, (f.attrs["complete"], r.shape)
assert not np.all(r.reshape(751, -1) == 0, axis=1).any()
t = f["series/time"][:]
assert np.all(np.diff(t) > 0) and abs(t[-1] - 1500) < 1e-9
PY
    # resume on the same full disk: refuses cleanly (exit 1), never complete
    expect "$size: resumed on the full disk fails" 1 $BIN run --resume "$MNT/o.h5"
    grep_err "$size: and says why" "No space left on device"
    if frames=$(consistent "$MNT/o.h5" 2>&1); then
      ok "$size: still consistent after the failed resume"
    else
      bad "$size: still consistent after the failed resume" "$frames"
    fi
  else
    ok "$size: no file left under the final name"
  fi
  # an XDMF beside it describes exactly the frames stored (none if no file)
  if [ -e "$MNT/o.xmf" ]; then
    nx=$(grep -c '<Grid Name="frame' "$MNT/o.xmf")
    nh=$(/usr/bin/python3 -c "import sys, h5py; print(h5py.File(sys.argv[1], 'r')['series/time'].shape[0])" "$MNT/o.h5" 2>/dev/null)
    [ "$nx" = "${nh:-none}" ] && ok "$size: the XDMF lists the $nx stored frames" || bad "$size: XDMF" "$nx frames, file ${nh:-none}"
  fi
  [ -z "$(ls "$MNT" | grep -v '^o.h5$' | grep -v '^o.xmf$')" ] && ok "$size: no temporary file left" || bad "$size: leftovers" "$(ls "$MNT")"
  rm -f "$TMPD/o.h5"
  umount "$MNT"
done
finish
