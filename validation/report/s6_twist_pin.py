"""Section 6: twist with the pin (actuation A with twist)."""

import math

from .common import SLENDER, Section, g


def run(w, figdir):
    sec = Section("6. Twist with the pin (actuation A)", figdir)
    a = w.run(["steady", "--actuation", "A", "--psi", "15", "--slenderness", SLENDER, "--sp", "0.1:1e3:5"])
    b = w.run(["run", "scenes/actA-sp10.ini", "--no-output", "--set", "rod.twist=true"])
    sec.p("docs/model.md's argument: the pin leaves the first edge's material frame free, and the part of the "
          "couple along the tilted first segment, T_xy sin(tilt), turns it; the rod then spins about its own axis "
          "against the spin drag, so a steady state is a relative equilibrium (the material angles growing at an "
          "unknown rate fixed by the axial moment balance), not a fixed point of the residual; and the tumbling "
          "runs reach edges pointing down, where the reference frame is singular. whirl therefore refuses it:")
    sec.table(["command", "exit", "message"], [["`%s`" % r.cmd, str(r.rc), r.message()[:200]] for r in (a, b)])
    n = w.run(["steady", "--actuation", "A", "--no-twist", "--psi", "15", "--slenderness", SLENDER,
               "--sp", "0.1:1e3:5"])
    rows = []
    if n.rc == 0:
        d = n.tsv()
        for i in range(len(d["Sp"])):
            t = math.radians(d["tilt_deg"][i])
            rows.append([g(d["Sp"][i], 3), g(d["Txy"][i], 4), g(d["tilt_deg"][i], 4),
                         g(d["Txy"][i] * math.sin(t), 4), g(d["Tz"][i], 4)])
    sec.p("The evidence for the size of the effect: without twist the axial part of the couple goes to the pin. "
          "Along the no-twist steady states (`%s`) that part, T_xy sin(tilt), is comparable to the axial torque "
          "Tz the drag balances, so it is not a small correction: a twisting rod would spin." % n.cmd)
    sec.table(["Sp", "Txy", "tilt [deg]", "Txy sin(tilt)", "Tz"], rows)
    return sec.text()
