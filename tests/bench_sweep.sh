#!/bin/sh
# bench_sweep.sh (make bench): whirl sweep on a sweep of rod runs.
#   - the speedup of -j 2 over -j 1 (target >= 1.8 on 2 idle cores);
#   - the per-point overhead of the sweep machinery: the sweep's wall time
#     minus the points' own wall times (/table/wall_time), per point, and
#     against bare `whirl run` processes of the same points;
#   - with MPIBIN (make bench MPI=1): mpirun -n 2 -j 1 against -j 2.
# Nothing asserted: timing depends on the machine and its load (printed).
set -eu
BIN=${BIN:-bin/whirl}
MPIBIN=${MPIBIN:-}
PY=/usr/bin/python3
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
NPSI=${BENCH_SWEEP_NPSI:-4}
cat >"$T/b.ini" <<EOF
[sweep]
scene = $PWD/scenes/rod-sp10.ini
kind = run
[vary]
drive.psi = lin 5 20 $NPSI
drive.sp = 300, 1000
rod.segments = 100
numerics.t_end = 2000
output.interval = 100
numerics.steady_tol = 0
EOF
now() { date +%s.%N; }
el() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.3f", b - a }'; }
echo "bench_sweep: $((NPSI * 2)) rod runs (N = 100, Sp 300 and 1000, t_end 2000 s, 21 frames); load $(cut -d' ' -f1 /proc/loadavg), $(nproc) cores"
# CPU time beside the wall time: on a loaded machine (load above the number
# of cores) the wall times say more about the other processes than ours
cpu() { if [ -x /usr/bin/time ]; then /usr/bin/time -f '%U %S' -o "$T/cpu" "$@" >/dev/null 2>&1 || true; awk '{ printf "%.2f", $1 + $2 }' "$T/cpu"; else "$@" >/dev/null 2>&1 || true; echo "?"; fi; }
t0=$(now); c1=$(cpu $BIN sweep "$T/b.ini" -o "$T/j1.h5" -j 1); t1=$(now)
c2=$(cpu $BIN sweep "$T/b.ini" -o "$T/j2.h5" -j 2); t2=$(now)
w1=$(el "$t0" "$t1"); w2=$(el "$t1" "$t2")
echo "sweep -j 1: $w1 s ($c1 s CPU); -j 2: $w2 s ($c2 s CPU); speedup $(awk -v a="$w1" -v b="$w2" 'BEGIN { printf "%.2f", a / b }') (target >= 1.8)"
inner=$($PY -c "import h5py,sys; print('%.3f' % h5py.File(sys.argv[1],'r')['table/wall_time'][:].sum())" "$T/j1.h5")
n=$((NPSI * 2))
echo "per-point overhead of the sweep (-j 1 wall $w1 s - sum of the points' wall times $inner s) / $n: $(awk -v a="$w1" -v b="$inner" -v n=$n 'BEGIN { printf "%.1f ms", 1000 * (a - b) / n }')"
# the same points as bare whirl run processes
t3=$(now)
for psi in $($PY -c "import h5py,sys; t=h5py.File(sys.argv[1],'r')['table']; print(' '.join('%r:%r' % (a, b) for a, b in zip(t['drive.psi'][:], t['drive.sp'][:])))" "$T/j1.h5"); do
  $BIN run scenes/rod-sp10.ini -o "$T/bare.h5" --set "drive.psi=${psi%%:*}" --set "drive.sp=${psi##*:}" \
    --set rod.segments=100 --set numerics.t_end=2000 --set output.interval=100 \
    --set numerics.steady_tol=0 >/dev/null 2>&1
done
t4=$(now); wb=$(el "$t3" "$t4")
echo "bare whirl run x $n: $wb s; sweep -j 1 - bare, per point: $(awk -v a="$w1" -v b="$wb" -v n=$n 'BEGIN { printf "%.1f ms", 1000 * (a - b) / n }')"
if [ -n "$MPIBIN" ] && [ -x "$MPIBIN" ]; then
  t5=$(now)
  mpirun -n 2 --oversubscribe --allow-run-as-root "$MPIBIN" sweep "$T/b.ini" -o "$T/m2.h5" -j 1 >/dev/null 2>&1
  t6=$(now); wm=$(el "$t5" "$t6")
  t7=$(now); mpirun -n 1 --allow-run-as-root "$MPIBIN" sweep "$T/b.ini" -o "$T/m1.h5" -j 1 >/dev/null 2>&1; t8=$(now)
  echo "mpirun -n 2 -j 1: $wm s (vs -j 2 threads $w2 s: MPI overhead $(el "$w2" "$wm") s in all); mpirun -n 1 -j 1: $(el "$t7" "$t8") s (vs -j 1 $w1 s: mpirun start-up)"
else
  echo "MPI: not built (make bench MPI=1)"
fi
