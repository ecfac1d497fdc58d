"""The torque ramps of actuation B: fig_hysteresis (whirl run)."""

import os

import numpy as np

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

from figures.common import FigureError, LAB, Scene, branches, interp_log, mm, save, whirl  # noqa: E402
from figures.rod_b import COL_DOWN, COL_UP, ROD_PSI, ROD_SEGMENTS, ROD_SLENDER, cont, plot_stability, rod_jumps  # noqa: E402


def read_ramp(h5, scene):
    import h5py

    if not os.path.isfile(h5):
        raise FigureError("whirl run %s -o %s exited 0 but wrote no file" % (scene, h5))
    try:
        with h5py.File(h5, "r") as f:
            g = f["/series"]
            d = {k: np.asarray(g[k][...], dtype=float)
                 for k in ("time", "torque", "Fz", "clamp_rate")}
            d["tau"] = float(g.attrs["tau"])
            p = f["/params"].attrs if "/params" in f else {}
            d["segments"] = int(p["segments"]) if "segments" in p else 0
    except (OSError, KeyError) as e:
        raise FigureError("%s (written by whirl run %s): %s" % (h5, scene, e))
    n = len(d["time"])
    if n < 10 or any(len(d[k]) != n for k in ("torque", "Fz", "clamp_rate")):
        raise FigureError("%s: /series too short or of unequal lengths" % h5)
    d["Sp"] = d["clamp_rate"] * d["tau"]
    return d


def ramp_phases(d):
    """(start, peak): the ramp leaves its initial torque after frame start and
    turns at frame peak; frames before start are the settling at fixed torque."""
    T = d["torque"]
    moved = np.nonzero(np.abs(T - T[0]) > 1e-9 * abs(T[0]))[0]
    start = max(int(moved[0]) - 1, 0) if len(moved) else 0
    peak = int(np.argmax(T))
    if not start < peak < len(T) - 1:
        raise FigureError("the torque series does not go up and back down")
    return start, peak


def ramp_jump(d, i0, i1, t_fold, s_other):
    """The jump of a ramp phase (frames i0..i1): the frame where log Sp changes
    fastest; Fz when the applied torque passes the fold (the last state the
    branch has) and one tau after the jump, with the continuation's Fz on the
    other branch at that torque."""
    sp = np.maximum(d["Sp"][i0:i1 + 1], 1e-300)
    k = i0 + int(np.argmax(np.abs(np.diff(np.log(sp)))))
    T, t, F = d["torque"], d["time"], d["Fz"]
    up = T[i1] > T[i0]
    # the frame at which the applied torque passes the fold's Tz
    past = np.nonzero((T[i0:k + 1] >= t_fold) if up else (T[i0:k + 1] <= t_fold))[0]
    kb = i0 + int(past[0]) if len(past) else k
    ka = min(int(np.searchsorted(t, t[k] + d["tau"])), i1)
    # other branch of the continuation, at the applied torque of frame ka
    f_pred = interp_log(T[ka], s_other["Tz"], s_other["Fz"]) if (
        s_other["Tz"][0] <= T[ka] <= s_other["Tz"][-1]) else float("nan")
    seg = F[k:ka + 1]
    return {"k": k, "kb": kb, "ka": ka, "T_jump": 0.5 * (T[k] + T[k + 1]), "t_jump": t[k],
            "T_before": T[kb], "Fz_before": F[kb], "T_after": T[ka], "Fz_after": F[ka],
            "Fz_pred_after": f_pred, "Fz_max": seg.max(), "Fz_min": seg.min(), "up": up,
            "T_fold": t_fold}


def arrow(ax, x, y, i, di, color, ms=16):
    n = len(x)
    a, b = max(min(i, n - 1 - di), 0), max(min(i + di, n - 1), 0)
    if a == b:
        return
    ax.annotate("", xy=(x[b], y[b]), xytext=(x[a], y[a]), zorder=6,
                arrowprops=dict(arrowstyle="-|>", color=color, lw=0, shrinkA=0, shrinkB=0,
                                mutation_scale=ms))


def fig_hysteresis(exe, out, tmp):
    runs = [("rampB-0mm.ini", "r0.h5"), ("rampB-2mm.ini", "r2.h5")]
    nseg = set()
    fig = plt.figure(figsize=(13.6, 10.8))
    gs = fig.add_gridspec(2, 2, height_ratios=[2.6, 1.0], hspace=0.5, wspace=0.3,
                          left=0.06, right=0.95, top=0.9, bottom=0.06)
    for col, ((name, fn), tag) in enumerate(zip(runs, "ab")):
        sc = Scene(name)
        if abs(sc.slenderness - float(ROD_SLENDER)) > 1e-3 or abs(sc.psi_deg - float(ROD_PSI)) > 1e-9:
            raise FigureError("%s is not the filament of fig_rodB (L/a, psi)" % sc.name)
        ecc = float("%.10g" % sc.E)
        h5 = os.path.join(tmp, fn)
        whirl(exe, ["run", sc.name, "-o", h5])
        d = read_ramp(h5, sc.name)
        nseg.add(d["segments"])
        s, f = cont(exe, ecc, "bend"), cont(exe, ecc, "bend", folds=True)
        if len(f["Sp"]) != 2:
            raise FigureError("the rod at delta_o/L = %g has %d folds, expected 2" % (ecc, len(f["Sp"])))
        lo, _, hi = branches(s, f, ("Sp", "Tz", "Fz"))
        i0, ip = ramp_phases(d)
        n = len(d["time"])
        ju = ramp_jump(d, i0, ip, f["Tz"][0], hi)
        jd = ramp_jump(d, ip, n - 1, f["Tz"][1], lo)
        T, F, t, Sp = d["torque"], d["Fz"], d["time"], d["Sp"]

        ax = fig.add_subplot(gs[0, col])
        plot_stability(ax, s["Tz"], s["Fz"], s["stable"], "k", 1.6, zorder=2)
        ax.plot(f["Tz"], f["Fz"], "o", color="k", mfc="w", mew=1.4, ms=7, zorder=5)
        ax.plot(T[:i0 + 1], F[:i0 + 1], color="0.6", lw=1.0, ls=":", zorder=3)
        ax.plot(T[i0:ip + 1], F[i0:ip + 1], color=COL_UP, lw=1.6, zorder=4)
        ax.plot(T[ip:], F[ip:], color=COL_DOWN, lw=1.6, zorder=4)
        for lo_i, hi_i, c, j in ((i0, ip, COL_UP, ju), (ip, n - 1, COL_DOWN, jd)):
            x, y = T[lo_i:hi_i + 1], F[lo_i:hi_i + 1]
            m = len(x)
            kj = j["k"] - lo_i
            for frac in (0.2, 0.5, 0.8):    # along the branches before and after the jump
                arrow(ax, x, y, int(frac * kj), 3, c)
                arrow(ax, x, y, int(kj + frac * (m - 1 - kj)), 3, c)
            # mid-jump: from the frame before to the one after the fastest change
            ax.annotate("", xy=(x[min(kj + 3, m - 1)], 0.5 * (y[kj] + y[min(kj + 3, m - 1)])),
                        xytext=(x[kj], y[kj]), zorder=6,
                        arrowprops=dict(arrowstyle="-|>", color=c, lw=1.2, mutation_scale=14))
        # where the jumps were measured
        for j, c in ((ju, COL_UP), (jd, COL_DOWN)):
            ax.plot([j["T_before"], j["T_after"]], [j["Fz_before"], j["Fz_after"]], "s", color=c,
                    ms=5, mec="k", mew=0.6, zorder=7)
        pad = 0.12 * (T.max() - T.min())
        ax.set_xlim(T.min() - pad, T.max() + pad)
        fmin, fmax = F[i0:].min(), F[i0:].max()
        ax.set_ylim(min(0.0, fmin) - 0.04 * (fmax - fmin), fmax + 0.08 * (fmax - fmin))
        ax.set_xlabel(r"applied torque $T_z L/\kappa$ (/series/torque)")
        ax.set_ylabel(LAB["Fz"])
        ax.grid(alpha=0.3)
        h = [Line2D([], [], color="k", lw=1.6), Line2D([], [], color="k", lw=1.4, ls=(0, (4, 2.5))),
             Line2D([], [], ls="", marker="o", color="k", mfc="w", mew=1.4, ms=7),
             Line2D([], [], color=COL_UP, lw=1.6), Line2D([], [], color=COL_DOWN, lw=1.6),
             Line2D([], [], color="0.6", lw=1.0, ls=":"),
             Line2D([], [], ls="", marker="s", color="0.5", mec="k", mew=0.6, ms=5)]
        lab = [r"rod, no twist ($N = %s$): stable steady states" % ROD_SEGMENTS,
               "unstable (actuation B)", r"folds: $T_z = %.4g$, $%.4g$ ($Sp = %.3g$, $%.3g$)"
               % (f["Tz"][0], f["Tz"][1], f["Sp"][0], f["Sp"][1]),
               r"ramp up, $t = %.0f$ to $%.0f$ s" % (t[i0], t[ip]),
               r"ramp down, $t = %.0f$ to $%.0f$ s" % (t[ip], t[-1]),
               r"settling at fixed torque, $t < %.0f$ s" % t[i0],
               r"$F_z$ at the fold's $T_z$ and $\tau$ after the jump"]
        ax.legend(h, lab, loc="upper left", fontsize=8)
        rows = []
        js = rod_jumps(s, f)
        steady = {"up": (js["Fz_from_up"], js["Fz_to_up"]), "down": (js["Fz_from_down"], js["Fz_to_down"])}
        for j, w in ((ju, "up"), (jd, "down")):
            r_ = j["Fz_after"] / j["Fz_before"]
            a_, b_ = steady[w]
            rows.append(r"%s: jump at $T_z = %.4g$ (fold %.4g): ramp $F_z$ %.4f at the fold's $T_z$ $\to$ "
                        r"%.4f at $T_z = %.4g$ ($\times%.3g$)" "\n"
                        r"      steady states: %.4f $\to$ %.4f at the fold's $T_z$ ($\times%.3g$), "
                        r"%.4f at $T_z = %.4g$"
                        % (w, j["T_jump"], j["T_fold"], j["Fz_before"], j["Fz_after"], j["T_after"], r_,
                           a_, b_, b_ / a_, j["Fz_pred_after"], j["T_after"]))
        ax.text(-0.02, -0.1, "\n".join(rows), transform=ax.transAxes, ha="left", va="top", fontsize=8)
        ax.set_title(r"(%s) %s: $\delta_o = %s$, $F_z$ along the torque ramp"
                     % (tag, sc.name, mm(sc.ecc)), fontsize=11)

        # the crank's rate against time
        ax2 = fig.add_subplot(gs[1, col])
        ok = Sp > 0
        for a_, b_, c, ls in ((0, i0, "0.6", ":"), (i0, ip, COL_UP, "-"), (ip, n - 1, COL_DOWN, "-")):
            sl = slice(a_, b_ + 1)
            ax2.plot(t[sl][ok[sl]], Sp[sl][ok[sl]], color=c, lw=1.5, ls=ls)
        for v in f["Sp"]:
            ax2.axhline(v, color="k", lw=0.7, ls=(0, (4, 2.5)))
        ax2.text(t[0] + 0.01 * (t[-1] - t[0]), f["Sp"][0] * 1.08, "folds' $Sp$", ha="left", va="bottom",
                 fontsize=7.5)
        for j, c in ((ju, COL_UP), (jd, COL_DOWN)):
            ax2.axvline(j["t_jump"], color=c, lw=0.8, ls=":")
        ax2.set_yscale("log")
        ax2.set_xlim(t[0], t[-1])
        ax2.set_xlabel(r"time $t$ [s] ($\tau = \eta_\perp L^4/\kappa = %.0f$ s)" % d["tau"])
        ax2.set_ylabel(r"crank rate $\omega\tau = Sp$")
        ax2.grid(which="both", alpha=0.25)
        ax2t = ax2.twinx()
        ax2t.plot(t, T, color="0.45", lw=0.9, ls="--")
        ax2t.set_ylabel(r"$T_z L/\kappa$ applied (grey dashed)", fontsize=8, color="0.35")
        ax2t.tick_params(labelsize=7, colors="0.35")
        ax2.set_title(r"(%s') the crank's rate (/series/clamp_rate $\times\,\tau$) and the applied torque"
                      % tag, fontsize=10)
    fig.suptitle("Hysteresis of actuation B: a slow torque ramp (whirl run, rod without twist, "
                 r"$N = %s$) over the rod's steady states ($N = %s$)" "\n"
                 r"$L/a = %s$, $\psi = %s^\circ$; the force jumps at the folds of $T_z(Sp)$"
                 % (", ".join(str(v) for v in sorted(nseg)), ROD_SEGMENTS, ROD_SLENDER, ROD_PSI), fontsize=11)
    save(fig, out, "fig_hysteresis.png")


# ---------------------------------------------------------------- main

# ---------------------------------------------------------------- the rod under actuation A

# amplitudes of the runs from rest (scenes/actA-sp10.ini), and their length
