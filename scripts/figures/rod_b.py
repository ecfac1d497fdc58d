"""The rod under actuation B: fig_rodB, fig_rodB_shape (whirl continue)."""


import numpy as np

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.ticker import MaxNLocator, NullFormatter  # noqa: E402

from figures.common import FigureError, LAB, jumps, mm, save, whirl_tsv  # noqa: E402


# ---------------------------------------------------------------- the rod under actuation B

# the seed's filament: L = 5 cm, a = 435 um, psi = 15 deg
ROD_PSI = "15"
ROD_SLENDER = "114.9425"   # 0.05 / 435e-6
ROD_SEGMENTS = "100"
ROD_ECC = (0.0, 0.04)     # delta_o / L for delta_o = 0 and 2 mm

COL_BEND = "C0"           # rod without twist (pure bending elastica)
COL_TWIST = "C3"          # rod with twist and spin drag
COL_UP = "C1"             # torque ramp going up
COL_DOWN = "C2"           # torque ramp going down

_CONT = {}


def cont(exe, ecc, model, folds=False):
    """whirl continue for the seed's filament at delta_o/L = ecc; model is
    "linear", "bend" (--no-twist) or "twist".  Cached: the figures share curves."""
    key = (ecc, model, folds)
    if key not in _CONT:
        args = ["continue", "--psi", ROD_PSI, "--slenderness", ROD_SLENDER,
                "--eccentricity", "%.10g" % ecc]
        if model == "linear":
            args.append("--linear")
        else:
            args += ["--segments", ROD_SEGMENTS] + (["--no-twist"] if model == "bend" else [])
        if folds:
            args.append("--folds")
        s = whirl_tsv(exe, args)
        if not folds and len(s["Sp"]) < 2:
            raise FigureError("whirl %s printed fewer than two rows" % " ".join(args))
        for k in ("Sp", "Fz", "Tz", "Txy", "delta", "dtheta", "stable"):
            if k not in s:
                raise FigureError("whirl %s: no column %s" % (" ".join(args), k))
        s["adt"] = np.abs(s["dtheta"])
        _CONT[key] = s
    return _CONT[key]


def stability_runs(stable):
    """Split a curve into runs of line segments of equal style: a segment is
    dashed (unstable) when both its ends are unstable rows, so that a stable run
    reaches the fold rows (stable 0) that end it.  Yields (i0, i1, is_stable),
    the rows i0..i1 inclusive."""
    seg = (np.asarray(stable[:-1]) > 0.5) | (np.asarray(stable[1:]) > 0.5)
    i = 0
    while i < len(seg):
        j = i
        while j + 1 < len(seg) and seg[j + 1] == seg[i]:
            j += 1
        yield i, j + 1, bool(seg[i])
        i = j + 1


def plot_stability(ax, x, y, stable, color, lw, zorder=2):
    """x against y, stable parts solid, unstable parts dashed."""
    for i0, i1, st in stability_runs(stable):
        ax.plot(x[i0:i1 + 1], y[i0:i1 + 1], color=color, lw=lw if st else 0.85 * lw,
                ls="-" if st else (0, (4, 2.5)), zorder=zorder, solid_capstyle="butt")


def fold_text(f):
    return ", ".join("%.3g" % v for v in f["Sp"])


def model_handles(f_bend, f_twist, f_lin):
    """Legend entries shared by the actuation-B figures."""
    h = [Line2D([], [], color=MODEL_STYLE["linear"][0], lw=0.8), Line2D([], [], color=COL_BEND, lw=2.4)]
    lab = [r"linear model (whirl continue --linear), folds $Sp = %s$" % fold_text(f_lin),
           r"rod, no twist ($N = %s$), folds $Sp = %s$" % (ROD_SEGMENTS, fold_text(f_bend))]
    if f_twist is not None:
        h.append(Line2D([], [], color=COL_TWIST, lw=2.0))
        lab.append(r"rod with twist ($N = %s$), folds $Sp = %s$" % (ROD_SEGMENTS, fold_text(f_twist)))
    h += [Line2D([], [], color="k", lw=1.6), Line2D([], [], color="k", lw=1.4, ls=(0, (4, 2.5))),
          Line2D([], [], ls="", marker="o", color="k", mfc="w", mew=1.4, ms=6)]
    lab += ["stable under a constant axial torque", "unstable (actuation B)",
            r"folds of $T_z(Sp)$ (whirl continue --folds)"]
    return h, lab


def rod_jumps(s, f):
    """jumps() of figure 5 on a continuation curve (Sp increases along it)."""
    return jumps({k: s[k] for k in ("Sp", "Tz", "Fz")}, {k: f[k] for k in ("Sp", "Tz", "Fz")})


def zoom_folds(ax, lines, models, rect, lws, yk="Fz", logy=True):
    """An inset on the folds of the curves lines[model] = (sweep, folds), yk
    against Tz; x linear, y log (or linear)."""
    ins = ax.inset_axes(rect)
    for model in models:
        s_, f_ = lines[model]
        col, lw = MODEL_STYLE[model]
        plot_stability(ins, s_["Tz"], s_[yk], s_["stable"], col, lws * lw, zorder=4 if model == "linear" else 3)
        ins.plot(f_["Tz"], np.abs(f_[yk]), "o", color=col, mfc="w", mew=1.2, ms=4.5, zorder=5)
    ft = np.concatenate([lines[m][1]["Tz"] for m in models])
    fy = np.abs(np.concatenate([lines[m][1][yk] for m in models]))
    if len(ft):
        span = ft.max() - ft.min()
        ins.set_xlim(ft.min() - 0.5 * span, ft.max() + 0.5 * span)
        if logy:
            ins.set_ylim(0.2 * fy.min(), 2.0 * fy.max())
        else:
            yspan = fy.max() - fy.min()
            ins.set_ylim(fy.min() - 0.6 * yspan, fy.max() + 0.6 * yspan)
    ins.xaxis.set_major_locator(MaxNLocator(5))
    if logy:
        ins.set_yscale("log")
        ins.yaxis.set_major_locator(matplotlib.ticker.LogLocator(subs=(1.0, 2.0, 5.0)))
        ins.yaxis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda v, _: "%g" % v))
        ins.yaxis.set_minor_formatter(NullFormatter())
    ins.tick_params(labelsize=7, which="both")
    ins.grid(which="both", alpha=0.25)
    ins.set_title("the folds (zoom, linear $T_z$)", fontsize=8)
    ax.indicate_inset_zoom(ins, edgecolor="0.5")
    return ins


# colour and line width of each model in the actuation-B figures
MODEL_STYLE = {"linear": ("0.15", 0.8), "bend": (COL_BEND, 2.4), "twist": (COL_TWIST, 2.0)}


def fig_rodB(exe, out):
    fig, axs = plt.subplots(1, 2, figsize=(13.6, 7.0))
    fig.subplots_adjust(left=0.06, right=0.985, top=0.86, bottom=0.21, wspace=0.17)
    models = ("twist", "bend", "linear")   # the linear model last: thin, on top
    for ax, ecc, tag in zip(axs, ROD_ECC, "ab"):
        lines = {m: (cont(exe, ecc, m), cont(exe, ecc, m, folds=True)) for m in models}
        for model in models:
            (s, f), (col, lw) = lines[model], MODEL_STYLE[model]
            plot_stability(ax, s["Tz"], s["Fz"], s["stable"], col, lw, zorder=4 if model == "linear" else 3)
            ax.plot(f["Tz"], f["Fz"], "o", color=col, mfc="w", mew=1.4,
                    ms=4.5 if model == "linear" else 6.5, zorder=5)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(LAB["Tz"])
        ax.set_ylabel(LAB["Fz"])
        ax.grid(which="both", alpha=0.25)
        h, lab = model_handles(lines["bend"][1], lines["twist"][1], lines["linear"][1])
        ax.legend(h, lab, loc="lower right", fontsize=7.8, framealpha=0.95)
        notes = []
        for model, name in (("linear", "linear model"), ("bend", "rod, no twist"), ("twist", "rod with twist")):
            j = rod_jumps(*lines[model])
            if j is not None:
                notes.append(r"%s: up $\times%.2f$ at $T_zL/\kappa = %.3g$ ($F_z$ %.3g $\to$ %.3g), "
                             r"down $\div%.2f$ at $T_zL/\kappa = %.3g$ (%.3g $\to$ %.3g)"
                             % (name, j["Fz_to_up"] / j["Fz_from_up"], j["Tz_up"], j["Fz_from_up"],
                                j["Fz_to_up"], j["Fz_from_down"] / j["Fz_to_down"], j["Tz_down"],
                                j["Fz_from_down"], j["Fz_to_down"]))
        ax.text(0.0, -0.11, "Jumps of $F_z L^2/\\kappa$ from a fold to the other stable branch at the "
                "same $T_z$:\n" + "\n".join(notes), transform=ax.transAxes, ha="left", va="top",
                fontsize=8)
        zoom_folds(ax, lines, models, [0.05, 0.55, 0.40, 0.40], 0.8)
        ax.set_title(r"(%s) $\delta_o = %s$ ($\delta_o/L = %g$)" % (tag, mm(ecc * 0.05), ecc), fontsize=11)
    fig.suptitle("Seed figures 3(b) and 5 with the rod: force against axial torque (actuation B), "
                 "nonlinear rod over the linear model\n"
                 r"$L = 5$ cm, $L/a = %s$, $\psi = %s^\circ$, $Sp = 0.1$ to $10^4$ (whirl continue); "
                 r"at high $T_z$ the rod with twist pays the spin drag $\zeta_r\omega L$"
                 % (ROD_SLENDER, ROD_PSI), fontsize=11)
    save(fig, out, "fig_rodB.png")


def fig_rodB_shape(exe, out):
    ecc = ROD_ECC[1]
    lin, flin = cont(exe, ecc, "linear"), cont(exe, ecc, "linear", folds=True)
    rod, frod = cont(exe, ecc, "bend"), cont(exe, ecc, "bend", folds=True)
    fig, axs = plt.subplots(1, 2, figsize=(12.4, 5.4))
    for ax, yk, tag, logy in ((axs[0], "delta", r"(a) $\delta$ against $T_z$ (seed 6c)", False),
                              (axs[1], "adt", r"(b) wrapping angle against $T_z$ (seed 6d)", True)):
        plot_stability(ax, rod["Tz"], rod[yk], rod["stable"], *MODEL_STYLE["bend"], zorder=3)
        ax.plot(frod["Tz"], np.abs(frod[yk]), "o", color=COL_BEND, mfc="w", mew=1.4, ms=6.5, zorder=5)
        plot_stability(ax, lin["Tz"], lin[yk], lin["stable"], *MODEL_STYLE["linear"], zorder=4)
        ax.plot(flin["Tz"], np.abs(flin[yk]), "o", color=MODEL_STYLE["linear"][0], mfc="w", mew=1.3,
                ms=4.5, zorder=5)
        ax.set_xscale("log")
        if logy:
            ax.set_yscale("log")
        ax.set_xlabel(LAB["Tz"])
        ax.set_ylabel(LAB["dtheta"] if yk == "adt" else LAB["delta"])
        ax.grid(which="both", alpha=0.25)
        ax.set_title(tag, fontsize=11)
        h, lab = model_handles(frod, None, flin)
        ax.legend(h, lab, loc="upper right" if yk == "delta" else "lower right", fontsize=8)
        zoom_folds(ax, {"bend": (rod, frod), "linear": (lin, flin)}, ("bend", "linear"),
                   [0.06, 0.06, 0.40, 0.45] if yk == "delta" else [0.06, 0.50, 0.40, 0.45],
                   0.8, yk=yk, logy=logy)
    fig.suptitle(r"Seed figure 6(c, d) with the rod: free end's distance to the axis and wrapping angle "
                 r"against axial torque" "\n"
                 r"$\delta_o = %s$ ($\delta_o/L = %g$), $L/a = %s$, $\psi = %s^\circ$, rod without twist "
                 r"over the linear model (whirl continue)" % (mm(ecc * 0.05), ecc, ROD_SLENDER, ROD_PSI),
                 fontsize=11)
    fig.tight_layout(rect=(0, 0, 1, 0.95))
    save(fig, out, "fig_rodB_shape.png")


# ---------------------------------------------------------------- the hysteresis of the torque ramp
