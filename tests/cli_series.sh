#!/bin/sh
# cli_series.sh: /series/sp, /series/curvature and /series/velocity of runs
# (docs/output.md) against the speed-controlled steady state of `whirl
# steady -o` (/states), and a resumed file of an older version (without them).
. tests/lib_cli.sh
PY=/usr/bin/python3

# the steady state at Sp = 2 (psi 15, N = 40, no twist, the slenderness of
# scenes/rampB-0mm.ini): its Tz, then a torque run under that Tz from rest.
# At Sp = 2 the torque is below the lower fold's (0.093): Tz(Sp) is one to
# one there, so the crank can only settle at Sp = 2.
SL=$(awk 'BEGIN { printf "%.17g", 0.05 / 435e-6 }')
expect "steady state at Sp 2" 0 $BIN steady --sp 2:2:1 --psi 15 --slenderness "$SL" --segments 40 --no-twist -o "$TMPD/st.h5"
TZ=$(table | sed -n 2p | cut -f3)
expect "torque run under its Tz = $TZ" 0 $BIN run scenes/rampB-0mm.ini --set drive.schedule=0:1 --set drive.tz="$TZ" \
  --set numerics.t_end=15000 --set numerics.steady_tol=1e-9 --set numerics.rtol=1e-9 -o "$TMPD/tq.h5"
grep -q '^steady=1' "$ERR" && ok "the torque run becomes steady" || bad "torque run steady" "$(tail -3 "$ERR")"
$PY - "$TMPD/tq.h5" "$TMPD/st.h5" >"$TMPD/py.out" 2>&1 <<'PY' && ok "torque run at steady: sp, curvature, velocity those of the steady state" || bad "torque run vs steady" "$(cat "$TMPD/py.out")"
import sys, h5py, numpy as np
f, s = h5py.File(sys.argv[1], "r"), h5py.File(sys.argv[2], "r")
sp = f["series/sp"][:]
assert f["series/sp"].attrs["units"] == b"1"
# sp = clamp_rate tau (the same number in the run's units)
tau = f["series"].attrs["tau"]
assert np.allclose(sp, f["series/clamp_rate"][:] * tau, rtol=1e-14, atol=0)
# The torque printed with 12 digits (%.12g: 5e-13 relative, and
# dln Tz/dln Sp ~ 1 at Sp 2), the stop at |xdot| <= 1e-9 |v| (steady_tol),
# IDA at rtol 1e-9 and Newton's 1e-10: Sp to ~1e-9; 1e-7 leaves a factor 100.
err = abs(sp[-1] - 2) / 2
print("measured: final sp %.12g, relative error %.2g" % (sp[-1], err))
assert err <= 1e-7, err
# the shape: the run's last frame turned back by its clamp angle is the
# steady state (the clamp's frame); its curvature the state's, to the
# same ~1e-9 (1e-6 of the largest curvature leaves room for N^2 = 1600
# amplifying the positions' error in second differences)
k_run, k_st = f["series/curvature"][-1], s["states/curvature"][0]
assert k_run.shape == k_st.shape == (41,) and k_run[-1] == 0 and k_st[-1] == 0
dk = np.abs(k_run - k_st).max() / np.abs(k_st).max()
print("measured: curvature run vs steady: %.2g of max %.4g" % (dk, np.abs(k_st).max()))
assert dk <= 1e-6, dk
# the steady state's velocity is Sp e_z x r (L/tau, the lab frame at t = 0)
r, v = s["states/r"][0], s["states/velocity"][0]
assert s["states/velocity"].attrs["units"] == b"L/tau"
assert np.abs(v - np.stack([-2 * r[:, 1], 2 * r[:, 0], 0 * r[:, 0]], axis=1)).max() <= 1e-15
# and the run's, in the lab at its last frame, Omega e_z x r in L/s, up to
# what the stop leaves: the steady test (docs/scenes.md) stops at a measured
# u <= steady_tol/4 + nu, nu = c_j (rtol max|x| + atol)/max|v| the noise of
# the rates IDA returns, 1..4 rtol at the steps of a run near steady (the
# same page): with rtol = steady_tol = 1e-9, |xdot| <= ~5e-9; 1e-8 bounds it
rl, vl, om = f["series/r"][-1], f["series/velocity"][-1], f["series/clamp_rate"][-1]
rot = np.stack([-om * rl[:, 1], om * rl[:, 0], 0 * rl[:, 0]], axis=1)
dv = np.abs(vl - rot).max() / np.abs(rot).max()
print("measured: run's velocity vs Omega e_z x r: %.2g relative" % dv)
assert dv <= 1e-8, dv
PY
sed 's/^/  /' "$TMPD/py.out" | grep measured

# a file of an older version (no /series/sp, curvature, velocity), stopped
# half-way (made from a run to 1500 s: the three removed and complete set
# to 0; its checkpoint is its last frame), resumed to 3000 s: --resume
# derives sp (clamp_rate tau) and the curvature (from r) of the old frames,
# leaves their velocity NaN (never stored) and computes all three for the
# new ones, as an uninterrupted run to 3000 s does
TQ="scenes/rampB-0mm.ini --set rod.segments=20 --set drive.schedule=0:0.6 --set numerics.rtol=1e-11"
expect "uninterrupted torque run" 0 $BIN run $TQ --set numerics.t_end=3000 -o "$TMPD/ref.h5"
expect "the first half" 0 $BIN run $TQ --set numerics.t_end=1500 -o "$TMPD/old.h5"
$PY - "$TMPD/old.h5" >"$TMPD/py.out" 2>&1 <<'PY' && ok "made an older, unfinished file ($(cat "$TMPD/py.out") frames)" || bad "older file" "$(cat "$TMPD/py.out")"
import sys, h5py
with h5py.File(sys.argv[1], "r+") as f:
    for k in ("sp", "curvature", "velocity"):
        del f["series/" + k]
    f.attrs["complete"] = 0
    print(f["series/time"].shape[0], end="")
PY
expect "resume the older file to 3000 s" 0 $BIN run --resume "$TMPD/old.h5" --set numerics.t_end=3000
$PY - "$TMPD/ref.h5" "$TMPD/old.h5" >"$TMPD/py.out" 2>&1 <<'PY' && ok "resumed older file: sp and curvature derived, velocity NaN before the resume only" || bad "resumed older file" "$(cat "$TMPD/py.out")"
import sys, h5py, numpy as np
a, b = h5py.File(sys.argv[1], "r"), h5py.File(sys.argv[2], "r")
assert b.attrs["complete"] == 1 and a["series/time"].shape == b["series/time"].shape
# IDA restarts at the checkpoint with its own history: rtol 1e-11 there,
# and the curvature as computed (the old frames: from the stored r, exactly
# the same formula): 1e-7 of their scale leaves a factor 100 over what the
# restart changes
for k in ("sp", "curvature"):
    x, y = a["series/" + k][:], b["series/" + k][:]
    assert np.abs(x - y).max() <= 1e-7 * np.abs(x).max(), (k, np.abs(x - y).max())
v = b["series/velocity"][:]
bad = ~np.isfinite(v).all(axis=(1, 2))
n_old = int(bad.sum())
assert 0 < n_old < v.shape[0] and bad[:n_old].all() and not bad[n_old:].any(), bad
w = a["series/velocity"][:]
assert np.abs(v[n_old:] - w[n_old:]).max() <= 1e-7 * np.abs(w).max()
PY
finish
