#!/usr/bin/python3
"""Animate one whirl run: the filament moving in 3-D (lab frame) with the path of
its free end, and the observables against time below, a marker at the frame's time.

usage: /usr/bin/python3 scripts/animate.py IN.h5 OUT.gif [--fps F] [--frames N]
                                           [--every K] [--exaggerate X] [--dpi D]

IN.h5 is a whirl output file (docs/output.md):
* a rod run: the frames of /series/r (node positions over L, in the lab frame:
  node 1 turns with /series/clamp_angle, nothing to rotate) at the times
  /series/time [s], with /series/Fz, Tz, Txy, delta, dtheta; the time axis in s
  and, when /params has tau, in tau = eta_perp L^4/kappa above it;
* a linear file (/shape only): the steady shape over one period, /shape/r at
  /shape/t [periods] (in s when /params has period), its observables constant.
Datasets other than the positions may be missing: they are left out.

--every K    use every K-th stored frame (default 1)
--frames N   then N frames evenly spread over those, the first and the last
             included (default: all of them, at most 100); fewer stored: all,
             with a note on stderr
--fps F      frames per second of the animation (default 15)
--exaggerate X  draw x and y X times the scale of z (default 1: equal aspect)
--dpi D      resolution (default 80)

OUT.gif is written by Pillow (python3-pil); OUT.mp4 is piped to ffmpeg, which
must be on the PATH (Debian's ffmpeg; not a dependency of whirl).  The file is written under a temporary name and renamed.
Bad usage or input: one line on stderr, exit 2, nothing written; a failure while
writing: exit 1.
"""

import math
import os
import shutil
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_run import (OBSERVABLES, InputError, array, as_text, attr, check_positions,  # noqa: E402
                      fattr, group, open_h5, scalar)

DEFAULT_MAX_FRAMES = 100


def read(path):
    """Positions (T, P, 3), times (T), the time unit label, tau [s] or None, the
    observables {name: (T) array}, the title, and whether it is a linear period."""
    f = open_h5(path)
    with f:
        params = group(f, "/params")
        title = as_text(attr(group(f, "/scene"), "source", "")).strip() or os.path.basename(path)
        r = array(f, "/series/r")
        if r is not None:
            check_positions(path, r, "/series/r")
            n = r.shape[0]
            t = array(f, "/series/time", 1)
            tau = fattr(params, "tau")
            unit = "t [s]"
            if t is None or t.shape[0] != n:
                t, unit, tau = np.arange(n, dtype=float), "frame", None
            obs = {}
            for name, _ in OBSERVABLES:
                s = array(f, "/series/" + name, 1)
                if s is not None and s.shape[0] == n:
                    obs[name] = s
            return r, t, unit, tau, obs, title + " (rod run)", False
        r = array(f, "/shape/r")
        if r is None:
            raise InputError("%s: no positions to animate (neither /series/r nor /shape/r)" % path)
        check_positions(path, r, "/shape/r")
        n = r.shape[0]
        t = array(f, "/shape/t", 1)
        if t is None or t.shape[0] != n:
            t = np.arange(n, dtype=float) / n
        period = fattr(params, "period")
        unit = "t/T (one period)"
        if period is not None:
            t, unit = t * period, "t [s] (one period)"
        obs = {}
        for name, _ in OBSERVABLES:
            v = scalar(f, "/observables/" + name)
            if v is not None:
                obs[name] = np.full(n, v)
        return r, t, unit, None, obs, title + " (linear model, steady rotation)", True


def pick(n, every, frames):
    """Indices of the stored frames to draw."""
    idx = np.arange(0, n, every)
    want = frames if frames is not None else min(len(idx), DEFAULT_MAX_FRAMES)
    if want > len(idx):
        sys.stderr.write("animate: note: %d frames asked, %d available: using all\n" % (want, len(idx)))
        want = len(idx)
    if want < len(idx):
        sel = np.unique(np.round(np.linspace(0, len(idx) - 1, want)).astype(int))
        idx = idx[sel]
    return idx


def animate(inp, out, fps=15.0, frames=None, every=1, exaggerate=1.0, dpi=80):
    ext = os.path.splitext(out)[1].lower()
    if ext not in (".gif", ".mp4"):
        raise InputError("%s: the output must end in .gif or .mp4" % out)
    if ext == ".mp4" and shutil.which("ffmpeg") is None:
        raise InputError("%s: .mp4 needs ffmpeg, which is not installed (write a .gif)" % out)
    r, t, unit, tau, obs, title, periodic = read(inp)
    idx = pick(r.shape[0], every, frames)
    # matplotlib only now that the input is good (its start-up takes a second)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import MaxNLocator

    zlo = min(0.0, float(np.min(r[..., 2])))
    zhi = max(float(np.max(r[..., 2])), zlo + 1e-6)
    k = exaggerate
    half = max(1.1 * float(np.max(np.abs(r[..., :2]))), (0.25 if k == 1 else 0.02 / k) * (zhi - zlo),
               1e-6)

    names = [(n, lab) for n, lab in OBSERVABLES if n in obs]
    fig = plt.figure(figsize=(7.0, 8.5), dpi=dpi)
    top = 0.97
    h3 = 0.58 if names else 0.9
    ax = fig.add_axes([0.02, top - h3 + 0.06, 0.96, h3 - 0.08], projection="3d")
    ax.set_xlim(-half, half)
    ax.set_ylim(-half, half)
    ax.set_zlim(zlo, zhi)
    # the box's sides in proportion to the ranges (x, y times k): equal aspect at k = 1
    ax.set_box_aspect((2 * half * k, 2 * half * k, zhi - zlo))
    for a in (ax.xaxis, ax.yaxis):
        a.set_major_locator(MaxNLocator(3))
    ax.tick_params(labelsize=7)
    ax.set_xlabel(r"$x/L$", fontsize=8)
    ax.set_ylabel(r"$y/L$", fontsize=8)
    ax.set_zlabel(r"$z/L$", fontsize=8)
    ax.view_init(elev=15, azim=-60)
    ax.plot([0, 0], [0, 0], [zlo, zhi], color="0.5", lw=0.8, ls=":")
    aspect = "equal aspect" if k == 1 else "exaggerated ×%g (x, y %g times the scale of z)" % (k, k)
    ax.set_title("%s\nlab frame, %s" % (title, aspect), fontsize=9)
    (rod,) = ax.plot([], [], [], color="C0", lw=2.0)
    (trace,) = ax.plot([], [], [], color="0.45", lw=0.8)
    label = fig.text(0.03, top - h3 + 0.01, "", fontsize=9, va="bottom")
    if periodic:  # one period of a steady rotation: the free end's whole circle
        tip = np.concatenate([r[:, -1, :], r[:1, -1, :]], axis=0)
        trace.set_data_3d(tip[:, 0], tip[:, 1], tip[:, 2])

    markers = []
    if names:
        rows = (len(names) + 1) // 2
        gs = fig.add_gridspec(rows, 2, left=0.12, right=0.97, bottom=0.06, top=top - h3 - 0.04,
                              hspace=0.9, wspace=0.35)
        for i, (name, lab) in enumerate(names):
            a = fig.add_subplot(gs[i // 2, i % 2])
            a.plot(t, obs[name], color="C0", lw=1.0)
            a.set_ylabel(lab, fontsize=8)
            a.tick_params(labelsize=7)
            a.grid(alpha=0.3)
            if len(t) >= 2 and t[-1] > t[0]:
                a.set_xlim(t[0], t[-1])
            if i >= len(names) - 2:
                a.set_xlabel(unit, fontsize=8)
            if tau:
                sec = a.secondary_xaxis("top", functions=(lambda x, tau=tau: x / tau,
                                                          lambda u, tau=tau: u * tau))
                sec.tick_params(labelsize=6)
                if i < 2:
                    sec.set_xlabel(r"$t/\tau$", fontsize=7)
            vline = a.axvline(t[0], color="C3", lw=0.8)
            (dot,) = a.plot([t[0]], [obs[name][0]], "o", color="C3", ms=4)
            markers.append((name, vline, dot))

    # The still parts are drawn once; each frame restores them and draws only
    # the moving artists over them (a full redraw of the figure per frame costs
    # seconds: its text layout).
    moving = [rod, trace, label] + [m for _, vline, dot in markers for m in (vline, dot)]
    for m in moving:
        m.set_animated(True)
    canvas = fig.canvas
    canvas.draw()
    background = canvas.copy_from_bbox(fig.bbox)
    renderer = canvas.get_renderer()

    def frame(j):
        i = idx[j]
        p = r[i]
        rod.set_data_3d(p[:, 0], p[:, 1], p[:, 2])
        if not periodic:  # the free end's path up to now, from every stored frame
            tip = r[: i + 1, -1, :]
            trace.set_data_3d(tip[:, 0], tip[:, 1], tip[:, 2])
        if unit.startswith("t [s]"):
            txt = "t = %.4g s" % t[i]
            if tau:
                txt += r" = %.3g $\tau$" % (t[i] / tau)
        elif unit == "frame":
            txt = "frame %d" % i
        else:
            txt = "t/T = %.3f" % t[i]
        label.set_text(txt + "   (frame %d/%d)" % (j + 1, len(idx)))
        for name, vline, dot in markers:
            vline.set_xdata([t[i], t[i]])
            dot.set_data([t[i]], [obs[name][i]])
        canvas.restore_region(background)
        for m in moving:
            m.draw(renderer)
        w, h = canvas.get_width_height()
        return w, h, bytes(canvas.buffer_rgba())

    tmp = "%s.tmp.%d%s" % (out, os.getpid(), ext)
    try:
        if ext == ".gif":
            write_gif(tmp, frame, len(idx), fps)
        else:
            write_mp4(tmp, frame, len(idx), fps)
        os.replace(tmp, out)
    except BaseException:
        try:
            os.remove(tmp)
        except OSError:
            pass
        raise
    finally:
        plt.close(fig)
    return len(idx)


def write_gif(path, frame, n, fps):
    """The n frames frame(j) -> (w, h, RGBA bytes) as a looping GIF (Pillow)."""
    from PIL import Image

    images = []
    for j in range(n):
        w, h, buf = frame(j)
        images.append(Image.frombuffer("RGBA", (w, h), buf, "raw", "RGBA", 0, 1).convert("RGB")
                      .quantize(colors=255, method=Image.Quantize.MEDIANCUT))
    images[0].save(path, format="GIF", save_all=True, append_images=images[1:],
                   duration=int(round(1000.0 / fps)), loop=0)


def write_mp4(path, frame, n, fps):
    """The n frames as H.264 in an MP4, piped to ffmpeg as raw RGBA."""
    import subprocess

    w, h, buf = frame(0)
    cmd = ["ffmpeg", "-loglevel", "error", "-y", "-f", "rawvideo", "-pix_fmt", "rgba",
           "-s", "%dx%d" % (w, h), "-r", "%g" % fps, "-i", "-", "-pix_fmt", "yuv420p",
           "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-f", "mp4", path]
    proc = subprocess.Popen(cmd, stdin=subprocess.PIPE)
    try:
        proc.stdin.write(buf)
        for j in range(1, n):
            proc.stdin.write(frame(j)[2])
    finally:
        proc.stdin.close()
        rc = proc.wait()
    if rc != 0:
        raise RuntimeError("ffmpeg exited with status %d" % rc)


USAGE = ("usage: animate.py IN.h5 OUT.gif [--fps F] [--frames N] [--every K] "
         "[--exaggerate X] [--dpi D]")


def number(opt, v, integer, lo):
    try:
        x = int(v) if integer else float(v)
    except ValueError:
        x = None
    if x is None or not math.isfinite(x) or x < lo:
        raise InputError("%s: must be %s >= %g (got '%s')" % (opt, "an integer" if integer else "a number",
                                                            lo, v))
    return x


def parse(argv):
    opts = {"--fps": (float, 15.0), "--frames": (int, None), "--every": (int, 1),
            "--exaggerate": (float, 1.0), "--dpi": (int, 80)}
    val = {k: d for k, (_, d) in opts.items()}
    pos = []
    i = 0
    while i < len(argv):
        a = argv[i]
        if a in ("-h", "--help"):
            return "help"
        if a in opts:
            if i + 1 >= len(argv):
                raise InputError("%s needs a value (%s)" % (a, USAGE))
            integer = opts[a][0] is int
            lo = {"--fps": 1e-3, "--frames": 1, "--every": 1, "--exaggerate": 1, "--dpi": 10}[a]
            val[a] = number(a, argv[i + 1], integer, lo)
            i += 2
            continue
        if a.startswith("-") and a != "-":
            raise InputError("unknown option '%s' (%s)" % (a, USAGE))
        pos.append(a)
        i += 1
    if len(pos) != 2:
        raise InputError(USAGE)
    return pos[0], pos[1], val


def main(argv):
    try:
        args = parse(argv[1:])
        if args == "help":
            sys.stdout.write(__doc__)
            return 0
        inp, out, v = args
        if os.path.isdir(out):
            raise InputError("%s: is a directory" % out)
        n = animate(inp, out, fps=v["--fps"], frames=v["--frames"], every=v["--every"],
                    exaggerate=v["--exaggerate"], dpi=v["--dpi"])
    except InputError as e:
        sys.stderr.write("animate: %s\n" % e)
        return 2
    except (OSError, ValueError, RuntimeError) as e:
        msg = str(e).splitlines()[0] if str(e) else "failed"
        sys.stderr.write("animate: %s\n" % msg)
        return 1
    sys.stderr.write("wrote %s (%d frames)\n" % (out, n))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
