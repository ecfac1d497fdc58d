"""The seed's figures 2, 3, 5 and 6 from the linear model (and fig2 from a rod run)."""

import math
import os

import numpy as np

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.ticker import MaxNLocator, NullFormatter  # noqa: E402

from figures.common import FigureError, LAB, Scene, branches, jumps, mm, save, sweep, whirl  # noqa: E402
import plot_run  # noqa: E402  (draw_snapshots, shared with the one-run plot)


# ---------------------------------------------------------------- figure 2

def fig2(exe, out, tmp):
    scene = "scenes/fig2-shape.ini"
    h5 = os.path.join(tmp, "fig2.h5")
    whirl(exe, ["run", scene, "-o", h5])
    import h5py

    if not os.path.isfile(h5):
        raise FigureError("whirl run %s -o %s exited 0 but wrote no file" % (scene, h5))
    try:
        with h5py.File(h5, "r") as f:
            r = np.asarray(f["/shape/r"][...], dtype=float)
            params = f["/params"].attrs if "/params" in f else {}
            sp = float(params["sp"]) if "sp" in params else float("nan")
            psi_deg = float(params["psi_deg"]) if "psi_deg" in params else float("nan")
    except (OSError, KeyError) as e:
        raise FigureError("%s (written by whirl run %s): %s" % (h5, scene, e))
    if r.ndim != 3 or r.shape[2] != 3 or r.shape[0] < 1:
        raise FigureError("%s: /shape/r has shape %s, expected (frames, points, 3)" % (h5, r.shape))
    frames = r.shape[0]
    k1, k2 = 0, min(7, frames - 1)

    fig = plt.figure(figsize=(15.5, 6.2))
    gs = fig.add_gridspec(1, 4, width_ratios=[1.55, 0.8, 0.8, 1.25], wspace=0.35,
                          left=0.0, right=0.98, top=0.84, bottom=0.11)
    ax = fig.add_subplot(gs[0], projection="3d")
    plot_run.draw_snapshots(ax, r, lw=1.0, colorbar=False)
    ax.view_init(elev=16, azim=-60)
    ax.set_title("(a) %d snapshots over one period,\n$(x,y)$ projections below" % frames, fontsize=11)

    styles = [(k1, "C0", "-", r"$t = %d\,T/%d$" % (k1, frames)),
              (k2, "C3", "--", r"$t = %d\,T/%d$" % (k2, frames))]
    planes = [("(b) $(x, z)$ plane", 0, 2, r"$x/L$", r"$z/L$"),
              ("(c) $(y, z)$ plane", 1, 2, r"$y/L$", r"$z/L$"),
              ("(d) $(x, y)$ plane", 0, 1, r"$x/L$", r"$y/L$")]
    for i, (title, a, b, xl, yl) in enumerate(planes):
        axp = fig.add_subplot(gs[i + 1])
        for k, c, ls, lab in styles:
            axp.plot(r[k, :, a], r[k, :, b], color=c, ls=ls, lw=1.6, label=lab)
        axp.plot([r[k1, 0, a]], [r[k1, 0, b]], "ko", ms=4)
        axp.set_xlabel(xl)
        axp.set_ylabel(yl)
        axp.set_title(title, fontsize=11)
        axp.grid(alpha=0.3)
        axp.xaxis.set_major_locator(MaxNLocator(5 if b == 1 else 4))
        if b == 1:
            axp.set_aspect("equal", adjustable="datalim")
            axp.axhline(0, color="0.6", lw=0.6)
            axp.axvline(0, color="0.6", lw=0.6)
        else:
            axp.axvline(0, color="0.6", lw=0.6)
        axp.legend(fontsize=9, loc="best")
    fig.suptitle(r"Seed figure 2: shape of a filament driven at $z=0$, $l_\omega/L = %.3g$ "
                 r"($Sp = %.4g$), $\psi = %.3g^\circ$, linear model (whirl run %s)"
                 % (sp ** -0.25, sp, psi_deg, scene), fontsize=12)
    save(fig, out, "fig2.png")


# ---------------------------------------------------------------- figure 3

def asymptote_coefficients(scene):
    """Exact leading terms of the linear model, delta_o = 0 (docs/conventions.md)."""
    r, p2 = scene.r, scene.psi ** 2
    s8 = math.sin(math.pi / 8)
    return {
        "Fz_low": (1 - r) * 7.0 / 360.0 * p2,            # times Sp^2
        "Fz_high": (1 - r) * (1 - 1 / math.sqrt(2)) * p2,  # times Sp^(1/2)
        "cA": (1 - r) * 7.0 / 40.0,                      # Fz / Txy^2
        "cB_low": (1 - r) * 7.0 / 40.0 / p2,             # Fz / Tz^2, low Tz
        "cB_high": (1 - r) * (1 - 1 / math.sqrt(2)) / (2 * s8 ** 2 * p2),  # high Tz
    }


def fig3(exe, out):
    scene = Scene("fig3-force.ini")
    s = sweep(exe, scene, "0.1:1e4:400")
    folds = sweep(exe, scene, "0.1:1e4:400", folds=True)
    if len(s["Sp"]) == 0:
        raise FigureError("whirl linear printed no rows for %s" % scene.name)
    c = asymptote_coefficients(scene)
    rtxt = r"$r = \eta_\parallel/\eta_\perp = %.4f$ ($L/a = %.4g$), $\psi = %g^\circ$" % (
        scene.r, scene.slenderness, scene.psi_deg)

    # (a) Fz against Sp
    fig, ax = plt.subplots(figsize=(7.2, 5.4))
    ax.loglog(s["Sp"], s["Fz"], "k-", lw=2, label="linear model (whirl linear)")
    spl = np.logspace(-1, 1.7, 50)
    sph = np.logspace(1, 4, 50)
    ax.loglog(spl, c["Fz_low"] * spl ** 2, "C0--", lw=1.4,
              label=r"$Sp^2$: $(1-r)\,\frac{7}{360}\,\psi^2\,Sp^2$")
    ax.loglog(sph, c["Fz_high"] * sph ** 0.5, "C3--", lw=1.4,
              label=r"$Sp^{1/2}$: $(1-r)\,(1-\frac{1}{\sqrt{2}})\,\psi^2\,Sp^{1/2}$")
    ax.set_xlim(0.1, 1e4)
    ax.set_ylim(0.5 * s["Fz"].min(), 2 * s["Fz"].max())
    ax.set_xlabel(LAB["Sp"])
    ax.set_ylabel(LAB["Fz"])
    ax.set_title("Seed figure 3(a): propulsive force against Sp\n" + rtxt, fontsize=10)
    ax.grid(which="both", alpha=0.25)
    ax.legend(loc="upper left", fontsize=9)
    fig.tight_layout()
    save(fig, out, "fig3a.png")

    # (b) Fz against Txy (A) and Tz (B)
    fig, ax = plt.subplots(figsize=(7.2, 5.4))
    ax.loglog(s["Txy"], s["Fz"], "C0-", lw=2, label=r"actuation A: against $T_{xy}L/\kappa$")
    ax.loglog(s["Tz"], s["Fz"], "C3-", lw=2, label=r"actuation B: against $T_zL/\kappa$")
    ta = np.logspace(np.log10(s["Txy"].min()), np.log10(s["Txy"].max()), 50)
    ax.loglog(ta, c["cA"] * ta ** 2, "C0--", lw=1.2,
              label=r"A: $F_z = \frac{7}{40}(1-r)\,T_{xy}^2$ (low-$Sp$ limit)")
    tb = np.logspace(np.log10(s["Tz"].min()), np.log10(0.25), 50)
    ax.loglog(tb, c["cB_low"] * tb ** 2, "C1--", lw=1.2,
              label=r"B, low $T_z$: $\frac{7}{40}(1-r)\,T_z^2/\psi^2$")
    tb = np.logspace(np.log10(0.07), np.log10(s["Tz"].max()), 50)
    ax.loglog(tb, c["cB_high"] * tb ** 2, "C4--", lw=1.2,
              label=r"B, high $T_z$: $\frac{(1-r)(1-1/\sqrt{2})}{2\sin^2(\pi/8)}\,T_z^2/\psi^2$")
    if len(folds["Sp"]):
        ax.plot(folds["Tz"], folds["Fz"], "ko", ms=6, mfc="w", mew=1.5,
                label=r"folds of $T_z(Sp)$ (B): $Sp = %s$"
                % ", ".join("%.3g" % v for v in folds["Sp"]))
    ax.set_xlabel(r"$T_{xy} L/\kappa$ (A),  $T_z L/\kappa$ (B)")
    ax.set_ylabel(LAB["Fz"])
    ax.set_ylim(0.5 * s["Fz"].min(), 3 * s["Fz"].max())
    ax.set_title("Seed figure 3(b): force against the actuation torque\n" + rtxt, fontsize=10)
    ax.grid(which="both", alpha=0.25)
    ax.legend(loc="lower right", fontsize=8.5)
    fig.tight_layout()
    save(fig, out, "fig3b.png")


# ---------------------------------------------------------------- figure 5

def fig5(exe, out):
    names = ["fig5-ecc-0mm.ini", "fig5-ecc-2mm.ini", "fig5-ecc-10mm.ini", "fig5-ecc-40mm.ini"]
    colours = ["C0", "k", "C2", "C4"]
    fig = plt.figure(figsize=(8.4, 7.4))
    ax = fig.add_axes([0.10, 0.19, 0.86, 0.69])
    ins = ax.inset_axes([0.55, 0.05, 0.43, 0.42])
    notes = []
    for name, col in zip(names, colours):
        sc = Scene(name)
        s = sweep(exe, sc, "0.1:1e4:600")
        folds = sweep(exe, sc, "0.1:1e4:600", folds=True)
        if len(s["Sp"]) == 0:
            raise FigureError("whirl linear printed no rows for %s" % sc.name)
        thick = abs(sc.ecc - 0.002) < 1e-9
        lab = r"$\delta_o = %s$ ($\delta_o/L = %g$)%s" % (
            mm(sc.ecc), sc.E, "" if len(folds["Sp"]) else ", no fold")
        for a_, lw in ((ax, 3.0 if thick else 1.2), (ins, 2.4 if thick else 1.2)):
            a_.loglog(s["Tz"], s["Fz"], color=col, lw=lw, label=lab, zorder=3 if thick else 2)
            if len(folds["Sp"]):
                a_.plot(folds["Tz"], folds["Fz"], "o", color=col, ms=5, mfc="w", mew=1.5, zorder=4)
        j = jumps(s, folds)
        if j is not None:
            for t, f0, f1 in ((j["Tz_up"], j["Fz_from_up"], j["Fz_to_up"]),
                              (j["Tz_down"], j["Fz_from_down"], j["Fz_to_down"])):
                ins.annotate("", xy=(t, f1), xytext=(t, f0),
                             arrowprops=dict(arrowstyle="-|>", color=col, lw=1.0, ls=":",
                                             shrinkA=4, shrinkB=0, mutation_scale=9))
            notes.append(r"$\delta_o = %s$: up $\times%.2f$ at $T_zL/\kappa = %.3g$ (upper fold, $Sp = %.3g$), "
                         r"down $\div%.2f$ at $T_zL/\kappa = %.3g$ (lower fold, $Sp = %.3g$)"
                         % (mm(sc.ecc), j["Fz_to_up"] / j["Fz_from_up"], j["Tz_up"], folds["Sp"][0],
                            j["Fz_from_down"] / j["Fz_to_down"], j["Tz_down"], folds["Sp"][1]))
    handles, labels = ax.get_legend_handles_labels()
    handles.append(Line2D([], [], ls="", marker="o", color="0.3", mfc="w", mew=1.5))
    labels.append(r"folds of $T_z(Sp)$ (whirl linear --folds)")
    handles.append(Line2D([], [], ls=":", color="0.3"))
    labels.append(r"jump of $F_z$ at a fold, same $T_z$ (inset)")
    ax.legend(handles, labels, loc="upper left", fontsize=9)
    ins.set_xlim(0.06, 0.5)
    ins.set_ylim(4e-3, 0.6)
    ins.set_title("folds and jumps (zoom)", fontsize=8)
    ins.tick_params(labelsize=7, which="both")
    ins.xaxis.set_minor_formatter(NullFormatter())
    ins.yaxis.set_minor_formatter(NullFormatter())
    ins.set_xticks([0.07, 0.1, 0.2, 0.3, 0.4])
    ins.set_xticklabels(["0.07", "0.1", "0.2", "0.3", "0.4"])
    ins.set_yticks([0.01, 0.03, 0.1, 0.3])
    ins.set_yticklabels(["0.01", "0.03", "0.1", "0.3"])
    ins.grid(which="both", alpha=0.25)
    ax.indicate_inset_zoom(ins, edgecolor="0.5")
    fig.text(0.02, 0.015, "Thrust jumps at the folds (torque-driven, actuation B):\n" + "\n".join(notes)
             if notes else "no folds", ha="left", va="bottom", fontsize=8.5)
    ax.set_xlabel(LAB["Tz"])
    ax.set_ylabel(LAB["Fz"])
    ax.grid(which="both", alpha=0.25)
    ax.set_title("Seed figure 5: force against axial torque (actuation B), linear model\n"
                 r"$L = 5$ cm, $L/a = %.4g$, $\psi = 15^\circ$, $Sp = 0.1$ to $10^4$; "
                 r"thick: $\delta_o = 2$ mm (the experiment)" % (0.05 / 435e-6), fontsize=10)
    save(fig, out, "fig5.png")


# ---------------------------------------------------------------- figure 6

def fig6(exe, out):
    sc = Scene("fig6-wrapping.ini")
    s = sweep(exe, sc, "0.1:1e4:600")
    folds = sweep(exe, sc, "0.1:1e4:600", folds=True)
    s["adt"] = np.abs(s["dtheta"])
    folds["adt"] = np.abs(folds["dtheta"])
    keys = ("Sp", "Tz", "delta", "adt")
    lo, mid, hi = branches(s, folds, keys)

    fig, axs = plt.subplots(2, 2, figsize=(11.5, 8.6))
    panels = [(axs[0, 0], "Sp", "delta", "(a)", False),
              (axs[0, 1], "Sp", "adt", "(b)", True),
              (axs[1, 0], "Tz", "delta", "(c)", False),
              (axs[1, 1], "Tz", "adt", "(d)", True)]
    model_lab = r"linear model, $\delta_o = %s$ ($\delta_o/L = %g$)" % (mm(sc.ecc), sc.E)
    for ax, xk, yk, tag, logy in panels:
        stable = [lo] + ([hi] if hi is not None else [])
        for n, br in enumerate(stable):
            ax.plot(br[xk], br[yk], "k-", lw=1.8, label=model_lab if n == 0 else None)
        if mid is not None:
            ax.plot(mid[xk], mid[yk], "k--", lw=1.4, label="unstable (actuation B)")
            ax.plot(folds[xk], folds[yk], "o", color="C3", ms=5, mfc="w", mew=1.5,
                    label=r"folds: $Sp = %s$" % ", ".join("%.3g" % v for v in folds["Sp"]))
        ax.set_xscale("log")
        if logy:
            ax.set_yscale("log")
        ax.set_xlabel(LAB[xk])
        ax.set_ylabel(LAB["dtheta"] if yk == "adt" else LAB["delta"])
        ax.grid(which="both", alpha=0.25)
    # guides in (b): the E = 0 laws
    ax = axs[0, 1]
    spl = np.logspace(-1, 1.5, 40)
    ax.plot(spl, 11.0 / 120.0 * spl, "C0--", lw=1.2,
            label=r"$\propto Sp$ (guide: $\frac{11}{120}Sp$, exact for $\delta_o = 0$)")
    sph = np.logspace(1, 4, 40)
    ax.plot(sph, math.sin(3 * math.pi / 8) * sph ** 0.25 - math.pi / 8, "C3--", lw=1.2,
            label=r"$\propto Sp^{1/4}$ (guide: $\sin\frac{3\pi}{8}Sp^{1/4} - \frac{\pi}{8}$, $\delta_o = 0$)")
    titles = {"(a)": r"(a) $\delta$ against $Sp$",
              "(b)": r"(b) wrapping angle against $Sp$",
              "(c)": r"(c) $\delta$ against $T_z$",
              "(d)": r"(d) wrapping angle against $T_z$"}
    for ax, _, _, tag, _ in panels:
        ax.set_title(titles[tag], fontsize=11)
        ax.legend(fontsize=8, loc="best")
    # the Sp -> 0 limit: the straight filament, tip at delta_o/L + psi in the linear
    # model (its small-angle geometry) and at delta_o/L + sin(psi) for a rigidly tilted
    # rod (exact geometry; the seed's sin(psi) is this with the anchor on the axis)
    for ax in (axs[0, 0], axs[1, 0]):
        ax.axhline(sc.E + sc.psi, color="C2", lw=0.8, ls=":")
        ax.axhline(sc.E + math.sin(sc.psi), color="0.5", lw=0.8, ls=":")
        x0 = ax.get_xlim()[0] * 1.3
        # the two lines lie 0.003 apart: one label above, one below
        ax.text(x0, sc.E + sc.psi + 0.004, r"$\delta_o/L + \psi$ (linear model, $Sp \to 0$)",
                va="bottom", fontsize=8, color="C2")
        ax.text(x0, sc.E + math.sin(sc.psi) - 0.004,
                r"$\delta_o/L + \sin\psi$ (rigidly tilted rod)", va="top", fontsize=8, color="0.4")
    fig.suptitle(r"Seed figure 6: distance of the free end to the axis and wrapping angle, "
                 r"linear model, %s ($L/a = %.4g$, $\psi = %g^\circ$)"
                 % (sc.name, sc.slenderness, sc.psi_deg), fontsize=11)
    fig.tight_layout(rect=(0, 0, 1, 0.96))
    save(fig, out, "fig6.png")
