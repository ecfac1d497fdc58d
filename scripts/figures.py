#!/usr/bin/python3
"""Regenerate the seed paper's figures 2, 3, 5 and 6 (and their rod versions) from whirl's output.

usage: /usr/bin/python3 scripts/figures.py --whirl bin/whirl --out docs/figures

Runs the whirl program (subprocess) and plots what it prints (TSV: a header
line, then tab-separated rows) or writes (HDF5, docs/output.md):

  fig2.png   the shape at l_omega/L = 0.18, psi = 15 deg (scenes/fig2-shape.ini)
  fig3a.png  Fz against Sp, with the Sp^2 and Sp^(1/2) asymptotes
  fig3b.png  Fz against Txy (actuation A) and against Tz (actuation B)
  fig5.png   Fz against Tz for delta_o = 0, 2, 10, 40 mm (scenes/fig5-ecc-*.ini)
  fig6.png   delta and the wrapping angle against Sp and Tz (scenes/fig6-wrapping.ini)

and, with the nonlinear rod (whirl continue, actuation B; L/a = 114.9425, psi = 15):

  fig_rodB.png        Fz against Tz, delta_o = 0 and 2 mm: the rod without and with
                      twist over the linear model; stable solid, unstable dashed, folds
  fig_rodB_shape.png  delta and |dtheta| against Tz, delta_o = 2 mm, rod without twist
  fig_hysteresis.png  the torque ramps scenes/rampB-0mm.ini and rampB-2mm.ini (whirl run):
                      Fz against the applied torque over the rod's continuation curve,
                      and the crank's rate Sp against time
  fig_rodA.png        actuation A, the pinned rod (whirl steady --actuation A and whirl run
                      scenes/actA-sp10.ini): Fz and the tilt against the amplitude T_xy at
                      Sp = 10, stable and unstable steady states, and the runs from rest

Normalisations and signs are those of docs/conventions.md.  The asymptotes drawn dashed
are the linear model's exact leading terms, with r = eta_par/eta_perp and psi
in radians.  One line per file written goes to stderr; if whirl fails the
script stops with its message and a non-zero status.  Needs only the standard
library, numpy, h5py and matplotlib (Agg backend).
"""


import argparse
import os
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from figures.common import FigureError  # noqa: E402
from figures.seed import fig2, fig3, fig5, fig6  # noqa: E402
from figures.rod_b import fig_rodB, fig_rodB_shape  # noqa: E402
from figures.hysteresis import fig_hysteresis  # noqa: E402
from figures.rod_a import fig_rodA  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description="Regenerate the seed's figures 2, 3, 5, 6 and the rod's from whirl.")
    ap.add_argument("--whirl", required=True, help="path to the whirl program")
    ap.add_argument("--out", required=True, help="directory for the PNG files")
    args = ap.parse_args(argv)
    exe = os.path.abspath(args.whirl)
    if not (os.path.isfile(exe) and os.access(exe, os.X_OK)):
        sys.stderr.write("figures.py: %s is not an executable file (build it with make)\n" % args.whirl)
        return 2
    try:
        os.makedirs(args.out, exist_ok=True)
        with tempfile.TemporaryDirectory(prefix="whirl-figures-") as tmp:
            fig2(exe, args.out, tmp)
            fig3(exe, args.out)
            fig5(exe, args.out)
            fig6(exe, args.out)
            fig_rodB(exe, args.out)
            fig_rodB_shape(exe, args.out)
            fig_hysteresis(exe, args.out, tmp)
            fig_rodA(exe, args.out, tmp)
    except FigureError as e:
        sys.stderr.write("figures.py: %s\n" % e)
        return 1
    except OSError as e:
        sys.stderr.write("figures.py: %s\n" % e)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
