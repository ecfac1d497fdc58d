"""Shared by the report's sections: running whirl (cached, in parallel), its TSV,
markdown with the command beside every number, the figure style.

The cache: one JSON file per whirl invocation under build/report-cache/, keyed
by the SHA-256 of bin/whirl's bytes and the full command line (and the
timeout): a rebuilt binary recomputes everything, an unchanged one reuses every
result (stdout, stderr, exit status and the wall time measured when it ran)."""

import hashlib
import json
import math
import os
import shlex
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
from figures.common import LAB, DPI, FigureError, parse_tsv  # noqa: E402,F401  (shared with make figures)

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# the seed's filament: L = 5 cm, a = 435 um (L/a = 114.9425), delta_o = 2 mm = 0.04 L
SLENDER = "114.9425"
ECC_2MM = 0.04
# zeta_r / (eta_perp L^2) = (a/L)^2 (ln(L/a) + 1/2), the spin drag whirl steady uses
ZETA = (1 / 114.9425) ** 2 * (math.log(114.9425) + 0.5)
# Sp at 1 rpm for scenes/rod-experiment.ini (L 0.05, a 435e-6, E 0.7e6, eta 1)
SP_PER_RPM = (2 * math.pi / 60) * (4 * math.pi / (math.log(0.05 / 435e-6) + 0.5)) * 0.05 ** 4 / (
    0.7e6 * math.pi * 435e-6 ** 4 / 4)

QUICK = os.environ.get("REPORT_QUICK", "") not in ("", "0")


class Result:
    def __init__(self, args, rc, out, err, wall, cached):
        self.args, self.rc, self.out, self.err, self.wall, self.cached = args, rc, out, err, wall, cached

    @property
    def cmd(self):
        return command(self.args)

    def log(self):
        """The key=value lines whirl writes to stderr (steps, wall_time, max_drift, ...)."""
        d = {}
        for ln in self.err.splitlines():
            if "=" in ln and " " not in ln.split("=", 1)[0]:
                k, v = ln.split("=", 1)
                d[k] = v.split()[0] if v.split() else v
        return d

    def message(self):
        """stderr without the key=value lines: whirl's message."""
        lines = [ln for ln in self.err.splitlines() if ln.strip() and not (
            "=" in ln and " " not in ln.split("=", 1)[0])]
        return " ".join(lines).strip()

    def tsv(self):
        if self.rc != 0:
            raise FigureError("%s failed (exit %s): %s" % (self.cmd, self.rc, self.message()))
        return parse_tsv(self.out, self.cmd)

    def rows(self):
        """The TSV even after a failure (the rows printed before it), {} if none."""
        try:
            return parse_tsv(self.out, self.cmd)
        except FigureError:
            return {}


def command(args):
    return "bin/whirl " + " ".join(shlex.quote(a) for a in args)


def cmd(res):
    """Markdown for a command: `bin/whirl ...`."""
    return "`%s`" % (res.cmd if isinstance(res, Result) else command(res))


class Whirl:
    def __init__(self, exe, cache_dir, jobs=2):
        self.exe = os.path.abspath(exe)
        with open(self.exe, "rb") as fh:
            self.hash = hashlib.sha256(fh.read()).hexdigest()
        self.cache = cache_dir
        os.makedirs(cache_dir, exist_ok=True)
        self.jobs = jobs
        self.ran = 0
        self.hits = 0

    def _key(self, args, timeout):
        h = hashlib.sha256()
        h.update(self.hash.encode())
        h.update(json.dumps([list(args), timeout]).encode())
        return h.hexdigest()

    def h5path(self, tag):
        """A path in the cache for an output file (named by its command's key)."""
        return os.path.join(self.cache, tag + ".h5")

    def run(self, args, timeout=300):
        args = [str(a) for a in args]
        key = self._key(args, timeout)
        path = os.path.join(self.cache, key + ".json")
        if os.path.isfile(path):
            try:
                with open(path) as fh:
                    d = json.load(fh)
                self.hits += 1
                return Result(args, d["rc"], d["out"], d["err"], d["wall"], True)
            except (OSError, ValueError, KeyError):
                pass
        t0 = time.monotonic()
        try:
            p = subprocess.run([self.exe] + args, cwd=ROOT, stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, universal_newlines=True, timeout=timeout)
            rc, out, err = p.returncode, p.stdout, p.stderr
        except subprocess.TimeoutExpired as e:
            rc = "timeout"
            out = e.stdout.decode() if isinstance(e.stdout, bytes) else (e.stdout or "")
            err = "timed out after %g s" % timeout
        wall = time.monotonic() - t0
        self.ran += 1
        tmp = path + ".tmp%d" % os.getpid()
        with open(tmp, "w") as fh:
            json.dump({"args": args, "rc": rc, "out": out, "err": err, "wall": wall}, fh)
        os.replace(tmp, path)
        sys.stderr.write("report: %6.2f s  %s%s\n" % (wall, command(args),
                                                     "" if rc == 0 else "  (exit %s)" % rc))
        return Result(args, rc, out, err, wall, False)

    def map(self, arglists, timeout=300):
        """Run many commands, self.jobs at a time; results in order."""
        with ThreadPoolExecutor(max_workers=self.jobs) as ex:
            return list(ex.map(lambda a: self.run(a, timeout), arglists))


def sp_range(lo, hi, n):
    return "%.10g:%.10g:%d" % (lo, hi, n)


def g(x, digits=4):
    """A number for the markdown."""
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "n/a"
    return ("%%.%dg" % digits) % x


def rel(a, b):
    a, b = np.asarray(a, float), np.asarray(b, float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.abs(a - b) / np.abs(b)


def slope(x, y, k=3):
    """Local log-log slope over the last k points."""
    x, y = np.log(np.abs(x[-k:])), np.log(np.abs(y[-k:]))
    return float(np.polyfit(x, y, 1)[0])


def local_slopes(x, y):
    lx, ly = np.log(np.abs(x)), np.log(np.abs(y))
    return np.gradient(ly, lx)


class Section:
    """Markdown being written; figures go to figdir, named in the text relative to docs/."""

    def __init__(self, title, figdir, rel_figdir="figures/report"):
        self.lines = ["## " + title, ""]
        self.figdir = figdir
        self.rel = rel_figdir
        os.makedirs(figdir, exist_ok=True)

    def p(self, *text):
        self.lines.append(" ".join(text))
        self.lines.append("")

    def table(self, header, rows):
        self.lines.append("| " + " | ".join(header) + " |")
        self.lines.append("|" + "---|" * len(header))
        for r in rows:
            self.lines.append("| " + " | ".join(str(c).replace("|", "\\|") for c in r) + " |")
        self.lines.append("")

    def figure(self, fig, name, caption, commands):
        path = os.path.join(self.figdir, name)
        fig.savefig(path, dpi=DPI)
        plt.close(fig)
        sys.stderr.write("report: wrote %s\n" % path)
        self.lines.append("![%s](%s/%s)" % (caption, self.rel, name))
        self.lines.append("")
        self.lines.append("*%s*" % caption)
        self.lines.append("")
        self.commands(commands, "the commands behind %s" % name)

    def commands(self, commands, summary):
        cs = []
        for c in commands:
            s = c.cmd if isinstance(c, Result) else command(c)
            if s not in cs:
                cs.append(s)
        self.lines.append("<details><summary>%s (%d)</summary>" % (summary, len(cs)))
        self.lines.append("")
        self.lines.append("```")
        self.lines.extend(cs)
        self.lines.append("```")
        self.lines.append("</details>")
        self.lines.append("")

    def text(self):
        return "\n".join(self.lines) + "\n"


def logaxes(ax, x=True, y=True):
    if x:
        ax.set_xscale("log")
    if y:
        ax.set_yscale("log")
    ax.grid(which="both", alpha=0.25)


def stability_segments(ax, x, y, stable, color, lw=1.6, label=None):
    """x against y, stable parts solid, unstable dashed (figures.rod_b's style)."""
    from figures.rod_b import plot_stability
    plot_stability(ax, np.asarray(x), np.asarray(y), np.asarray(stable), color, lw)
    if label:
        ax.plot([], [], color=color, lw=lw, label=label)
