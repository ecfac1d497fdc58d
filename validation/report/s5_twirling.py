"""Section 5: twirling to whirling, psi = 0 with twist on."""

from .common import QUICK, SLENDER, SP_PER_RPM, ZETA, Section, g, plt, logaxes

OMEGA_C = 8.9   # Wolgemuth, Powers & Goldstein, PRL 84, 1623 (2000): omega_c ~ 8.9 A/(zeta_r L^2)


def run(w, figdir):
    sec = Section("5. Twirling to whirling", figdir)
    spc = OMEGA_C / ZETA
    sec.p("Wolgemuth, Powers & Goldstein (PRL 84, 1623, 2000): the straight filament spun about its own axis "
          "becomes unstable (Hopf) at omega_c ~ 8.9 A/(zeta_r L^2), i.e. Sp_c = 8.9/zeta with zeta = "
          "zeta_r/(eta_perp L^2) = %s at L/a = %s: Sp_c = %s (docs/model.md: whirl's own IDA bisection put it "
          "at 0.99-1.00 omega_c)." % (g(ZETA, 4), SLENDER, g(spc, 4)))
    r0 = w.run(["steady", "--psi", "0", "--slenderness", SLENDER, "--sp", "%g:%g:1" % (spc, spc)])
    if r0.rc != 0:
        sec.p("psi = 0 exactly: `%s` exits %s: \"%s\". The section therefore uses the imperfect bifurcation "
              "(psi = 0.01 deg) and runs from rest; with psi = 0 accepted, the same code runs at psi = 0."
              % (r0.cmd, r0.rc, r0.message()))
        psi = "0.01"
    else:
        psi = "0"
    c = w.run(["continue", "--psi", psi, "--slenderness", SLENDER, "--segments", "40" if QUICK else "60",
               "--sp", "%g:%g" % (0.1 * spc, 5 * spc)])
    rows = []
    if c.rc == 0:
        d = c.tsv()
        ch = [float(d["Sp"][i]) for i in range(1, len(d["Sp"])) if d["stable"][i] != d["stable"][i - 1]]
        sec.p("Eigenvalues (`%s`, stability under a constant axial torque): the stability changes at Sp = %s, "
              "i.e. %s Sp_c." % (c.cmd, ", ".join(g(x, 4) for x in ch) or "nowhere",
                                 ", ".join(g(x / spc, 3) for x in ch) or "-"))
        fig, ax = plt.subplots(figsize=(6, 4))
        ax.plot(d["Sp"] / spc, d["delta"], "C0-")
        ax.axvline(1, color="0.5", ls=":")
        logaxes(ax)
        ax.set_xlabel("Sp / Sp_c (Sp_c = 8.9/zeta)")
        ax.set_ylabel("delta")
        sec.figure(fig, "s5_delta.png", "the imperfect twirling state (psi = %s deg): delta against Sp/Sp_c" % psi, [c])
    else:
        sec.p("`%s` failed: %s" % (c.cmd, c.message()))
    fracs = () if QUICK else (0.95, 1.05)
    jobs = [["run", "scenes/rod-experiment.ini", "--no-output", "--set", "rod.twist=true", "--set",
             "drive.psi=%s" % psi, "--set", "rod.segments=40", "--set", "drive.rpm=%.8g" % (f * spc / SP_PER_RPM),
             "--set", "drive.schedule=0:1", "--set", "numerics.t_end=%g" % (10 * 761.0)] for f in fracs]
    for f, r in zip(fracs, w.map(jobs, timeout=240)):
        rows.append([g(f, 3), g(last_delta(r), 4), r.log().get("steady", "?"), g(r.wall, 3), "`%s`" % r.cmd])
    sec.p("Runs from rest at full speed (psi = %s deg, N = 40, 10 tau): the final delta (the tilt alone would give "
          "sin psi = %s); a whirling state has delta far above it:" % (psi, g(__import__("math").sin(
              __import__("math").radians(float(psi))), 3)))
    sec.table(["Sp/Sp_c", "final delta", "steady reached", "wall [s]", "command"], rows)
    sec.p("Not done: the frequency at onset (needs the eigenvalue's imaginary part, which `whirl continue` does not "
          "print) and the whirling shape from an HDF5 run.")
    return sec.text()


def last_delta(r):
    d = r.rows()
    return float(d["delta"][-1]) if d else float("nan")
