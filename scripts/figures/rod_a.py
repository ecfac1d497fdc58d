"""Actuation A, the pinned rod: fig_rodA (whirl steady --actuation A, whirl run)."""

import configparser
import math
import os
import sys

import numpy as np

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from figures.common import FigureError, LAB, Scene, save, whirl, whirl_tsv  # noqa: E402
from figures.rod_b import COL_BEND, COL_TWIST, ROD_PSI, plot_stability  # noqa: E402


RUNS_A = (0.3, 0.65, 1.0, 1.5, 2.0, 2.5, 3.5, 6.0)
RUN_A_TAU = 120   # run length in tau; the statistics are over the second half


def run_a(exe, sc, txy, tmp):
    """Fz and tilt of a run from rest at amplitude txy: mean, min, max over
    the second half, and the scene's tau."""
    import h5py

    h5 = os.path.join(tmp, "a%g.h5" % txy)
    tau = sc.tau
    whirl(exe, ["run", sc.name, "-o", h5, "--set", "drive.start=rest", "--set", "drive.txy=%r" % txy,
                "--set", "numerics.t_end=%r" % (RUN_A_TAU * tau),
                "--set", "output.interval=%r" % (tau / 8)])
    try:
        with h5py.File(h5, "r") as f:
            g = f["/series"]
            t = np.asarray(g["time"][...]) / float(g.attrs["tau"])
            fz, tilt = np.asarray(g["Fz"][...]), np.degrees(np.asarray(g["tilt"][...]))
    except (OSError, KeyError) as e:
        raise FigureError("%s (written by whirl run %s): %s" % (h5, sc.name, e))
    m = t >= RUN_A_TAU / 2
    if m.sum() < 10:
        raise FigureError("%s: too few frames" % h5)
    return {"Fz": (fz[m].mean(), fz[m].min(), fz[m].max()),
            "tilt": (tilt[m].mean(), tilt[m].min(), tilt[m].max())}


def fig_rodA(exe, out, tmp):
    sc = Scene("actA-sp10.ini")
    cp = configparser.ConfigParser(inline_comment_prefixes=(";", "#"))
    cp.read(sc.path)
    sp, nseg = cp.get("drive", "sp"), cp.get("rod", "segments")
    young = float(cp.get("rod", "young"))
    kappa = young * math.pi * sc.radius ** 4 / 4
    eta_perp = 4 * math.pi * float(cp.get("fluid", "viscosity")) / (math.log(sc.slenderness) + 0.5)
    sc.tau = eta_perp * sc.length ** 4 / kappa
    base = ["steady", "--actuation", "A", "--no-twist", "--slenderness", repr(sc.slenderness),
            "--segments", nseg]
    fam = whirl_tsv(exe, base + ["--sp", sp, "--txy", "0.03:30:90"])
    seed = whirl_tsv(exe, base + ["--psi", ROD_PSI, "--sp", "0.1:1e4:40"])
    lin = whirl_tsv(exe, ["linear", "--psi", ROD_PSI, "--slenderness", repr(sc.slenderness),
                          "--sp", "0.1:1e4:200"])
    unit = whirl_tsv(exe, ["linear", "--psi", repr(math.degrees(1.0)), "--slenderness",
                           repr(sc.slenderness), "--sp", sp])
    for k in ("Txy_applied", "tilt_deg", "stable", "growth"):
        if k not in fam:
            raise FigureError("whirl steady --actuation A: no column %s" % k)
    runs = [(t, run_a(exe, sc, t, tmp)) for t in RUNS_A]
    st = fam["stable"] > 0.5
    edge = np.flatnonzero(st[1:] != st[:-1])
    tc = (fam["Txy_applied"][edge[0]] * fam["Txy_applied"][edge[0] + 1]) ** 0.5 if len(edge) else float("nan")

    fig, axs = plt.subplots(1, 2, figsize=(13.6, 5.8))
    ax = axs[0]
    ax.loglog(lin["Txy"], lin["Fz"], color="k", lw=1.0, ls=":",
              label=r"linear model, $\psi = %s^\circ$, $Sp = 0.1 \ldots 10^4$" % ROD_PSI)
    ax.loglog(seed["Txy_applied"], seed["Fz"], color=COL_TWIST, lw=1.2, ls=(0, (4, 2.5)),
              label=r"rod, tilt $\approx %s^\circ$, $Sp = 0.1 \ldots 10^4$: all unstable" % ROD_PSI)
    plot_stability(ax, fam["Txy_applied"], fam["Fz"], fam["stable"], COL_BEND, 2.0)
    ax.plot([], [], color=COL_BEND, lw=2, label=r"rod at $Sp = %s$: stable steady states" % sp)
    ax.plot([], [], color=COL_BEND, lw=1.7, ls=(0, (4, 2.5)), label="unstable (precession grows)")
    for t, r in runs:
        m, lo, hi = r["Fz"]
        ax.errorbar([t], [max(m, 1e-4)], fmt="ks", ms=5, mfc="w")
    ax.plot([], [], "ks", ms=5, mfc="w",
            label=r"runs from rest, mean $F_z$ over $t = %d\ldots%d\,\tau$ (floored at $10^{-4}$)"
            % (RUN_A_TAU // 2, RUN_A_TAU))
    ax.axvline(tc, color="k", lw=0.8, alpha=0.5)
    below = [r["Fz"] for t, r in runs if t < tc]
    if below:
        ax.text(0.98, 0.04, "runs from rest below $T_c$: |mean $F_z$| $\\leq$ %.2g,\n"
                "oscillating between $\\pm$%.2g and $\\pm$%.2g"
                % (max(abs(b[0]) for b in below), min(b[2] for b in below), max(b[2] for b in below)),
                transform=ax.transAxes, ha="right", va="bottom", fontsize=8.5)
    ax.set_xlabel(LAB["Txy"] + " (applied amplitude)")
    ax.set_ylabel(LAB["Fz"])
    ax.set_ylim(1e-4, 5)
    ax.grid(which="both", alpha=0.25)
    ax.legend(loc="upper left", fontsize=8)
    ax.set_title("(a) thrust: steady states and runs from rest", fontsize=10)

    ax = axs[1]
    t_lin = np.degrees(fam["Txy_applied"] / unit["Txy"][0])
    # the linear model's tilt grows without bound; a tilt past 90 deg has no meaning
    lin = t_lin <= 90.0
    ax.semilogx(fam["Txy_applied"][lin], t_lin[lin], color="k", lw=1.0, ls=":",
                label=r"linear model: tilt $= T_{xy}/T_{xy}(\psi = 1\,\mathrm{rad})$, up to $90^\circ$")
    plot_stability(ax, fam["Txy_applied"], fam["tilt_deg"], fam["stable"], COL_BEND, 2.0)
    ax.plot([], [], color=COL_BEND, lw=2, label=r"rod at $Sp = %s$, steady: stable / unstable" % sp)
    for t, r in runs:
        m, lo, hi = r["tilt"]
        ax.errorbar([t], [m], yerr=[[m - lo], [hi - m]], fmt="ks", ms=5, mfc="w", capsize=3)
    ax.plot([], [], "ks", ms=5, mfc="w", label="runs from rest: mean tilt, bars min-max")
    ax.axvline(tc, color="k", lw=0.8, alpha=0.5)
    ax.text(tc * 1.05, 5, r"$T_c \approx %.3g$" % tc, fontsize=9)
    ax.set_ylim(0, 140)
    ax.set_xlabel(LAB["Txy"] + " (applied amplitude)")
    ax.set_ylabel(r"tilt of the tangent at the pin [deg]")
    ax.grid(which="both", alpha=0.25)
    ax.legend(loc="upper left", fontsize=8)
    ax.set_title("(b) tilt", fontsize=10)
    fig.suptitle("Actuation A with the rod on a free pin (no twist, $N = %s$, $L/a = %.4g$): below "
                 "$T_c$ the steady state is unstable and the runs from rest end tumbling with "
                 "zero mean thrust" % (nseg, sc.slenderness), fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.95))
    save(fig, out, "fig_rodA.png")
    for t, r in runs:
        sys.stderr.write("fig_rodA: T_xy %g: Fz mean %.4g [%.3g, %.3g], tilt mean %.1f [%.1f, %.1f]\n"
                         % ((t,) + r["Fz"] + r["tilt"]))
    sys.stderr.write("fig_rodA: stability changes at T_xy ~ %.4g (Sp %s)\n" % (tc, sp))
