#!/usr/bin/python3
"""The leading eigenvalue of the rod's steady state under the prescribed rate
(actuation B, the clamp turned at Sp), through libwhirl's public functions
(whirl_steady_goto, whirl_stability_rate: ARPACK shift-invert, whirl/stability.h).

usage: /usr/bin/python3 validation/report/onset_eigen.py --lib lib/libwhirl.so
       [--psi DEG] [--slenderness L_OVER_A] [--segments N] [--no-twist] --sp SP1,SP2,...

Prints TSV: Sp  lead (largest Re lambda, 1/tau)  lead_im (its |Im lambda|, 1/tau)
stable (1 stable, 0 unstable, 2 not resolved).  Why a script: `whirl continue`
prints only the stability verdict under torque control and `whirl steady` none
for actuation B, and the frequency at onset needs Im lambda under rate control
(the report's section 5).  Exit 1 with a message when a steady state or its
spectrum fails."""

import argparse
import ctypes
import math
import sys


class RodParams(ctypes.Structure):   # whirl_rod_params, include/whirl/rod.h
    _fields_ = [("segments", ctypes.c_int), ("twist", ctypes.c_int), ("drag_ratio", ctypes.c_double),
                ("psi", ctypes.c_double), ("ecc", ctypes.c_double), ("twist_stiffness", ctypes.c_double),
                ("zeta", ctypes.c_double)]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--lib", required=True)
    ap.add_argument("--psi", type=float, default=0.0)
    ap.add_argument("--slenderness", type=float, default=100.0)
    ap.add_argument("--segments", type=int, default=60)
    ap.add_argument("--no-twist", action="store_true")
    ap.add_argument("--sp", required=True)
    a = ap.parse_args(argv)
    try:
        lib = ctypes.CDLL(a.lib)
    except OSError as e:
        sys.stderr.write("onset_eigen.py: cannot load %s: %s\n" % (a.lib, e))
        return 1
    vp, dp = ctypes.c_void_p, ctypes.POINTER(ctypes.c_double)
    lib.whirl_drag_ratio_slender.restype = ctypes.c_double
    lib.whirl_drag_ratio_slender.argtypes = [ctypes.c_double]
    lib.whirl_params_rod_twist.argtypes = [ctypes.c_double, ctypes.c_double, dp, dp]
    lib.whirl_steady_alloc.restype = vp
    lib.whirl_steady_alloc.argtypes = [ctypes.POINTER(RodParams)]
    lib.whirl_steady_free.argtypes = [vp]
    lib.whirl_steady_goto.argtypes = [vp, ctypes.c_double]
    lib.whirl_steady_rod.restype = vp
    lib.whirl_steady_rod.argtypes = [vp]
    lib.whirl_steady_state.restype = dp
    lib.whirl_steady_state.argtypes = [vp]
    lib.whirl_stability_rate.argtypes = [vp, ctypes.c_double, dp, dp, dp]
    lib.whirl_error_message.restype = ctypes.c_char_p
    ts, zeta = ctypes.c_double(0), ctypes.c_double(0)
    lib.whirl_params_rod_twist(a.slenderness, 0.5, ctypes.byref(ts), ctypes.byref(zeta))  # WHIRL_POISSON_DEFAULT
    p = RodParams(a.segments, 0 if a.no_twist else 1, lib.whirl_drag_ratio_slender(a.slenderness),
                  math.radians(a.psi), 0.0, ts.value, zeta.value)
    sd = lib.whirl_steady_alloc(ctypes.byref(p))
    if not sd:
        sys.stderr.write("onset_eigen.py: cannot allocate the rod\n")
        return 1
    print("Sp\tlead\tlead_im\tstable")
    try:
        for sp in sorted(float(x) for x in a.sp.split(",")):
            if lib.whirl_steady_goto(sd, sp) != 0:
                sys.stderr.write("onset_eigen.py: %s\n" % lib.whirl_error_message().decode())
                return 1
            lead, im = ctypes.c_double(0), ctypes.c_double(0)
            v = lib.whirl_stability_rate(lib.whirl_steady_rod(sd), sp, lib.whirl_steady_state(sd),
                                         ctypes.byref(lead), ctypes.byref(im))
            if v < 0:
                sys.stderr.write("onset_eigen.py: the spectrum at Sp = %g: %s\n"
                                 % (sp, lib.whirl_error_message().decode()))
                return 1
            print("%.10g\t%.10g\t%.10g\t%d" % (sp, lead.value, im.value, v))
            sys.stdout.flush()
    finally:
        lib.whirl_steady_free(sd)
    return 0


if __name__ == "__main__":
    sys.exit(main())
