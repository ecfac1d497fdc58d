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
import configparser
import math
import os
import subprocess
import sys
import tempfile

import numpy as np

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.ticker import MaxNLocator, NullFormatter  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
import plot_run  # noqa: E402  (draw_snapshots, shared with the one-run plot)

# axis labels, normalised as in docs/conventions.md
LAB = {
    "Sp": r"$Sp = \omega\eta_\perp L^4/\kappa$",
    "Fz": r"$F_z L^2/\kappa$",
    "Tz": r"$T_z L/\kappa$",
    "Txy": r"$T_{xy} L/\kappa$",
    "delta": r"$\delta = r(L)/L$",
    "dtheta": r"$|\Delta\theta|$ [rad]",
}

DPI = 130


class FigureError(Exception):
    pass


# ---------------------------------------------------------------- whirl and scenes

def parse_tsv(text, what):
    """whirl's TSV: a header line, then rows of numbers.  Returns {column: array}
    (arrays of length 0 when only the header was printed)."""
    lines = [ln for ln in text.splitlines() if ln.strip()]
    if not lines:
        raise FigureError("%s: no output (expected a TSV header line)" % what)
    header = lines[0].split("\t")
    rows = []
    for i, ln in enumerate(lines[1:], start=2):
        fields = ln.split("\t")
        if len(fields) != len(header):
            raise FigureError("%s: line %d has %d fields, the header has %d: %r"
                              % (what, i, len(fields), len(header), ln))
        try:
            rows.append([float(x) for x in fields])
        except ValueError:
            raise FigureError("%s: line %d is not numeric: %r" % (what, i, ln))
    data = np.array(rows, dtype=float).reshape(len(rows), len(header))
    return {name: data[:, j] for j, name in enumerate(header)}


def whirl(exe, args, cwd=ROOT):
    """Run whirl with args, return its stdout; FigureError if it fails."""
    cmd = [exe] + list(args)
    shown = " ".join(["whirl"] + list(args))
    try:
        p = subprocess.run(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           universal_newlines=True, timeout=120)
    except OSError as e:
        raise FigureError("cannot run %s: %s" % (exe, e))
    except subprocess.TimeoutExpired:
        raise FigureError("%s: timed out" % shown)
    if p.returncode != 0:
        msg = p.stderr.strip() or "(no message)"
        raise FigureError("%s failed (exit status %d):\n%s" % (shown, p.returncode, msg))
    return p.stdout


def whirl_tsv(exe, args):
    return parse_tsv(whirl(exe, args), "whirl " + " ".join(args))


class Scene:
    """The few keys of a scene that the sweeps need (docs/scenes.md)."""

    def __init__(self, name):
        self.path = os.path.join(ROOT, "scenes", name)
        self.name = "scenes/" + name
        cp = configparser.ConfigParser(inline_comment_prefixes=(";", "#"))
        try:
            with open(self.path) as fh:
                cp.read_file(fh)
        except (OSError, configparser.Error) as e:
            raise FigureError("%s: %s" % (self.name, e))

        def num(section, key, default=None):
            if cp.has_option(section, key):
                try:
                    return float(cp.get(section, key))
                except ValueError:
                    raise FigureError("%s: %s.%s is not a number" % (self.name, section, key))
            if default is None:
                raise FigureError("%s: %s.%s missing" % (self.name, section, key))
            return default

        self.length = num("rod", "length")
        self.radius = num("rod", "radius")
        self.psi_deg = num("drive", "psi", 15.0)
        self.ecc = num("drive", "eccentricity", 0.0)
        self.slenderness = self.length / self.radius
        lg = math.log(self.slenderness)
        # drag coefficients over eta (only their ratio matters); a scene may give either
        eta = num("fluid", "viscosity", 1.0)
        perp = num("fluid", "eta_perp", 4 * math.pi * eta / (lg + 0.5))
        par_given = cp.has_option("fluid", "eta_par")
        par = num("fluid", "eta_par", 1.0) if par_given else (
            2 * math.pi * eta / (lg - 0.5) if lg > 0.5 else float("nan"))
        self.given_drag = par_given or cp.has_option("fluid", "eta_perp")
        self.r = par / perp  # eta_par / eta_perp
        self.E = self.ecc / self.length  # delta_o / L, the CLI's eccentricity
        self.psi = math.radians(self.psi_deg)

    def linear_args(self):
        drag = (["--drag-ratio", repr(self.r)] if self.given_drag
                else ["--slenderness", repr(self.slenderness)])
        return ["linear", "--psi", repr(self.psi_deg)] + drag + ["--eccentricity", repr(self.E)]


def sweep(exe, scene, sp, folds=False):
    args = scene.linear_args() + ["--sp", sp] + (["--folds"] if folds else [])
    return whirl_tsv(exe, args)


def save(fig, out, name):
    path = os.path.join(out, name)
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    sys.stderr.write("wrote %s\n" % path)


def mm(x):
    """delta_o in mm, for use inside mathtext."""
    return r"%g\,\mathrm{mm}" % round(1000 * x, 6)


# ---------------------------------------------------------------- branches and jumps

def branches(s, folds, keys):
    """Split a sweep at the two folds of Tz(Sp): (low-speed stable, unstable,
    high-speed stable), each a dict of arrays with the fold points included so
    that the pieces join.  With fewer than two folds, everything is one branch."""
    if len(folds["Sp"]) < 2:
        return {k: s[k] for k in keys}, None, None
    sp1, sp2 = folds["Sp"][0], folds["Sp"][1]

    def piece(mask, head=None, tail=None):
        out = {}
        for k in keys:
            v = s[k][mask]
            if head is not None:
                v = np.concatenate([[folds[k][head]], v])
            if tail is not None:
                v = np.concatenate([v, [folds[k][tail]]])
            out[k] = v
        return out

    lo = piece(s["Sp"] < sp1, tail=0)
    mid = piece((s["Sp"] > sp1) & (s["Sp"] < sp2), head=0, tail=1)
    hi = piece(s["Sp"] > sp2, head=1)
    return lo, mid, hi


def interp_log(x0, x, y):
    """y at x0 by linear interpolation in log x, log |y| (x increasing)."""
    return float(np.exp(np.interp(np.log(x0), np.log(x), np.log(np.abs(y)))))


def jumps(s, folds):
    """The force jumps of actuation B at the folds.  Up: at the upper fold's Tz
    (the local maximum, first row) from the low-speed branch to the high-speed
    branch at the same Tz.  Down: at the lower fold's Tz (second row) from the
    high-speed branch to the low-speed one.  None without two folds."""
    if len(folds["Sp"]) < 2:
        return None
    lo, _, hi = branches(s, folds, ("Sp", "Tz", "Fz"))
    t1, t2 = folds["Tz"][0], folds["Tz"][1]
    f1, f2 = folds["Fz"][0], folds["Fz"][1]
    if not (hi["Tz"][0] <= t1 <= hi["Tz"][-1] and lo["Tz"][0] <= t2 <= lo["Tz"][-1]):
        return None
    f_up = interp_log(t1, hi["Tz"], hi["Fz"])
    f_down = interp_log(t2, lo["Tz"], lo["Fz"])
    return {"Tz_up": t1, "Fz_from_up": f1, "Fz_to_up": f_up,
            "Tz_down": t2, "Fz_from_down": f2, "Fz_to_down": f_down}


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
        ax.text(x0, sc.E + sc.psi - 0.004, r"$\delta_o/L + \psi$ (linear model, $Sp \to 0$)", va="top",
                fontsize=8, color="C2")
        ax.text(x0, sc.E + math.sin(sc.psi) - 0.004,
                r"$\delta_o/L + \sin\psi$ (rigidly tilted rod)", va="top", fontsize=8, color="0.4")
    fig.suptitle(r"Seed figure 6: distance of the free end to the axis and wrapping angle, "
                 r"linear model, %s ($L/a = %.4g$, $\psi = %g^\circ$)"
                 % (sc.name, sc.slenderness, sc.psi_deg), fontsize=11)
    fig.tight_layout(rect=(0, 0, 1, 0.96))
    save(fig, out, "fig6.png")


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
