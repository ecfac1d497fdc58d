"""Section 7: the seed's testable claims, with whirl's verdict (linear and rod)."""

from .common import SLENDER, ECC_2MM, Section, g, slope

S = ["--slenderness", SLENDER]


def run(w, figdir):
    sec = Section("7. The seed's claims", figdir)
    rows = []

    def slope_claim(claim, q, lo, hi, expect, tol, extra=()):
        for model, a in (("linear", ["linear"]), ("rod", ["steady", "--no-twist", "--segments", "200"])):
            r = w.run(a + ["--psi", "15"] + S + list(extra) + ["--sp", "%g:%g:5" % (lo, hi)])
            if r.rc != 0:
                rows.append([claim, model, "failed: " + r.message()[:100], "`%s`" % r.cmd])
                continue
            d = r.tsv()
            s = slope(d["Sp"], d[q], 2)
            rows.append([claim, model, "%s: slope %s" % ("holds" if abs(s - expect) <= tol else "refuted", g(s, 3)),
                         "`%s`" % r.cmd])

    # tolerances: local slopes over the last half decade, the asymptote reached to ~0.05 in the exponent
    slope_claim("Fz ~ Sp^2 at low Sp", "Fz", 1e-3, 1e-2, 2, 0.05)
    slope_claim("Fz ~ Sp^1/2 at high Sp", "Fz", 3e4, 1e5, 0.5, 0.05)
    slope_claim("Tz ~ Sp at low Sp", "Tz", 1e-3, 1e-2, 1, 0.05)
    slope_claim("Tz ~ Sp^1/4 at high Sp", "Tz", 3e4, 1e5, 0.25, 0.05)
    slope_claim("Txy ~ Sp^1/4 at high Sp", "Txy", 3e4, 1e5, 0.25, 0.05)
    slope_claim("dtheta ~ Sp^1/4 at high Sp", "dtheta", 3e4, 1e5, 0.25, 0.05)
    slope_claim("Fz ~ Sp^3/4 at high Sp with eccentricity (delta_o = 40 mm)", "Fz", 3e4, 1e5, 0.75, 0.05,
                ("--eccentricity", "0.8"))
    for model, a in (("linear", ["continue", "--linear"]), ("rod", ["continue", "--no-twist", "--segments", "100"])):
        r = w.run(a + ["--psi", "15"] + S + ["--eccentricity", "0", "--sp", "0.1:1e4", "--folds"])
        d = r.tsv() if r.rc == 0 else {"Sp": []}
        rows.append(["onset of the unstable branch at Sp ~ 20 (delta_o = 0)", model,
                     "first fold at Sp %s" % (g(d["Sp"][0], 4) if len(d["Sp"]) else "none"), "`%s`" % r.cmd])
        for e, name in ((0.2, "10 mm"), (0.8, "40 mm")):
            r = w.run(a + ["--psi", "15"] + S + ["--eccentricity", "%g" % e, "--sp", "0.1:1e4", "--folds"])
            d = r.tsv() if r.rc == 0 else {"Sp": []}
            rows.append(["high eccentricity kills the unstable branch (delta_o = %s)" % name, model,
                         ("holds: no fold" if len(d["Sp"]) == 0 else "refuted: folds at %s" %
                          ", ".join(g(x, 3) for x in d["Sp"])), "`%s`" % r.cmd])
    from figures.common import jumps
    for model, a in (("linear", ["continue", "--linear"]), ("rod", ["continue", "--no-twist", "--segments", "100"])):
        base = a + ["--psi", "15"] + S + ["--eccentricity", "%g" % ECC_2MM, "--sp", "0.1:1e4"]
        c, f = w.run(base), w.run(base + ["--folds"])
        j = jumps(c.tsv(), f.tsv()) if c.rc == 0 and f.rc == 0 else None
        if j:
            up, down = j["Fz_to_up"] / j["Fz_from_up"], j["Fz_from_down"] / j["Fz_to_down"]
            rows.append(["Fz jumps x2 up, ~x10 down at the folds (delta_o = 2 mm)", model,
                         "up x%s, down x%s" % (g(up, 3), g(down, 3)), "`%s`, `%s`" % (c.cmd, f.cmd)])
        else:
            rows.append(["Fz jumps at the folds (delta_o = 2 mm)", model, "no jump (fewer than two folds)",
                         "`%s`" % f.cmd])
    r = w.run(["steady", "--actuation", "A", "--no-twist"] + S + ["--sp", "10", "--txy", "0.1:10:12"])
    if r.rc == 0:
        d = r.tsv()
        fz = d["Fz"]
        mono = all(fz[i + 1] > fz[i] for i in range(len(fz) - 1))
        rows.append(["actuation A: Fz monotonic, quadratic in Txy (Sp 10)", "rod (steady states)",
                     "%s; Fz/Txy^2 from %s to %s; stable at Txy %s only" % (
                         "monotonic" if mono else "NOT monotonic", g(fz[0] / d["Txy"][0] ** 2, 3),
                         g(fz[-1] / d["Txy"][-1] ** 2, 3),
                         ", ".join(g(t, 2) for t, s in zip(d["Txy"], d["stable"]) if s == 1) or "none"),
                     "`%s`" % r.cmd])
    sec.table(["claim", "model", "whirl's verdict", "command"], rows)
    sec.p("Not yet in the table: delta = sin psi - O(Sp^2) and the fall of delta / jump of dtheta at the fold "
          "(section 2's fig. 6 panels show them).")
    return sec.text()
