#!/usr/bin/python3
"""whirl's validation report: how far the linear model is from the rod, what
accuracy the rod buys for its run time, and whether extreme cases solve.

usage: /usr/bin/python3 validation/report.py --whirl bin/whirl

Prints three TSV tables on stdout, each after a line "# table: NAME" (and
a header line); progress goes to stderr.  Uses only whirl's own commands:

  linear_vs_rod    for psi = 1, 5, 15, 30, 45 deg (E = 0, L/a = 100): the
                   largest relative difference between `whirl linear` and
                   `whirl steady --no-twist --segments 200` over Sp = 0.1..1e4
                   of Fz, Tz, Txy and delta, and the Sp where it is largest.
                   The seed's claim: geometric nonlinearity is weak.
  error_vs_time    the run from rest to steady of scenes/rod-sp1000.ini (Sp
                   1000, psi 15, L/a 115, no twist) at N = 25 .. 400: the error
                   of its final Fz and delta against the steady state of N =
                   800 (Newton; above N ~ 1000 the residual's rounding floor
                   eps N^4 stops Newton), its wall time and IDA steps.
  extreme          cases at the edge of the range (Sp = 1e5, psi = 80 deg,
                   E = 0.5, twist at Sp = 1e4, actuation A at 80 deg of tilt,
                   a torque-driven ramp): exit status, wall time, and one
                   observable.
"""

import argparse
import os
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
from figures.common import parse_tsv  # noqa: E402  (the TSV parser make figures uses)


def whirl(exe, args):
    t0 = time.monotonic()
    p = subprocess.run([exe] + args, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       universal_newlines=True, timeout=600)
    return p.returncode, p.stdout, p.stderr, time.monotonic() - t0


def tsv(text):
    """whirl's TSV as a list of row dicts (figures.common.parse_tsv, shared with make figures)."""
    if not text.strip():
        return []
    cols = parse_tsv(text, "whirl")
    names = list(cols)
    return [{k: float(cols[k][i]) for k in names} for i in range(len(cols[names[0]]))]


def must(exe, args):
    rc, out, err, wall = whirl(exe, args)
    if rc != 0:
        sys.stderr.write("report.py: whirl %s failed (%d): %s\n" % (" ".join(args), rc, err.strip()))
        sys.exit(1)
    return tsv(out), wall


def linear_vs_rod(exe):
    print("# table: linear_vs_rod")
    print("psi_deg\tquantity\tmax_rel_diff\tat_Sp")
    for psi in ("1", "5", "15", "30", "45"):
        sweep = ["--psi", psi, "--slenderness", "100", "--eccentricity", "0", "--sp", "0.1:1e4:41"]
        lin, _ = must(exe, ["linear"] + sweep)
        rod, _ = must(exe, ["steady", "--no-twist", "--segments", "200"] + sweep)
        for q in ("Fz", "Tz", "Txy", "delta"):
            worst, at = 0.0, 0.0
            for a, b in zip(lin, rod):
                d = abs(b[q] - a[q]) / abs(a[q]) if a[q] != 0 else 0.0
                if d > worst:
                    worst, at = d, a["Sp"]
            print("%s\t%s\t%.4g\t%.4g" % (psi, q, worst, at))
        sys.stderr.write("report.py: linear vs rod at psi %s done\n" % psi)


def error_vs_time(exe):
    """The run from rest to steady (scenes/rod-sp1000.ini: Sp 1000, psi 15, no
    twist, steady_tol 1e-6) at N segments: its final Fz and delta against the
    steady state of N = 800 (Newton), and the run's own wall time."""
    print("# table: error_vs_time")
    print("segments\tFz_rel_err\tdelta_rel_err\twall_s\tsteps")
    ref, _ = must(exe, ["steady", "--no-twist", "--psi", "15", "--slenderness", "114.9425",
                        "--sp", "1000:1000:1", "--segments", "800"])
    for n in (25, 50, 100, 200, 400):
        rc, out, err, _ = whirl(exe, ["run", "scenes/rod-sp1000.ini", "--no-output", "--set",
                                      "rod.segments=%d" % n])
        if rc != 0:
            sys.stderr.write("report.py: run at N = %d failed: %s\n" % (n, err.strip()))
            sys.exit(1)
        log = dict(ln.split("=", 1) for ln in err.splitlines() if "=" in ln)
        r = tsv(out)[0]
        print("%d\t%.4g\t%.4g\t%s\t%s" % (n, abs(r["Fz"] / ref[0]["Fz"] - 1),
                                          abs(r["delta"] / ref[0]["delta"] - 1),
                                          log.get("wall_time", "nan"), log.get("steps", "nan")))
    sys.stderr.write("report.py: error against run time done\n")


EXTREME = [
    ("Sp 1e5, N 400", ["steady", "--no-twist", "--sp", "1e5:1e5:1", "--segments", "400"], "Fz"),
    ("psi 80 deg", ["steady", "--no-twist", "--psi", "80", "--sp", "0.1:1e4:9"], "Fz"),
    ("E 0.5, psi 60", ["steady", "--no-twist", "--psi", "60", "--eccentricity", "0.5",
                       "--sp", "0.1:1e4:9"], "Tz"),
    ("twist, Sp 1e4", ["steady", "--psi", "15", "--sp", "0.1:1e4:9"], "Tz"),
    ("actuation A, Txy 30 at Sp 10", ["steady", "--actuation", "A", "--no-twist", "--sp", "10",
                                      "--txy", "30:30:1"], "tilt_deg"),
    ("continuation psi 45", ["continue", "--psi", "45", "--segments", "100", "--no-twist",
                             "--folds"], "Sp"),
    ("torque ramp, N 200", ["run", "scenes/rampB-0mm.ini", "--no-output", "--set",
                            "rod.segments=200"], "Fz"),
]


def extreme(exe):
    print("# table: extreme")
    print("case\texit\twall_s\tquantity\tlast_value")
    for name, args, q in EXTREME:
        rc, out, err, wall = whirl(exe, args)
        rows = tsv(out) if rc == 0 else []
        v = rows[-1][q] if rows and q in rows[-1] else float("nan")
        print("%s\t%d\t%.3f\t%s\t%.6g" % (name, rc, wall, q, v))
        sys.stderr.write("report.py: %s: exit %d in %.2f s\n" % (name, rc, wall))


def main():
    ap = argparse.ArgumentParser(description="whirl's validation report (TSV on stdout)")
    ap.add_argument("--whirl", required=True)
    a = ap.parse_args()
    exe = os.path.abspath(a.whirl)
    linear_vs_rod(exe)
    error_vs_time(exe)
    extreme(exe)
    return 0


if __name__ == "__main__":
    sys.exit(main())
