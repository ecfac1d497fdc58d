#!/usr/bin/python3
"""Plot one whirl run: its centreline snapshots over one period and its observables.

usage: /usr/bin/python3 scripts/plot_run.py IN.h5 OUT.png

Reads the HDF5 layout of docs/output.md: /shape/r (frames x points x 3, lengths
over L, lab frame), /observables (Fz, Tz, Txy, delta, dtheta, normalised as in
docs/conventions.md) and the attributes of /params (sp, psi_deg, eccentricity_over_length).
Missing datasets or attributes are left out of the figure rather than fatal,
except the shape itself.  The figure is the seed's figure 2(a): the snapshots in
3-D, with their projections in the (x, y) plane drawn on a plane below the
anchor.  Needs only numpy, h5py and matplotlib (Agg backend).
"""

import os
import sys

import numpy as np

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib import cm  # noqa: E402
from matplotlib.colors import Normalize  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402

# The observables of docs/conventions.md, their labels and normalisations.
OBSERVABLES = [
    ("Fz", r"$F_z L^2/\kappa$"),
    ("Tz", r"$T_z L/\kappa$"),
    ("Txy", r"$T_{xy} L/\kappa$"),
    ("delta", r"$\delta = r(L)/L$"),
    ("dtheta", r"$\Delta\theta$ [rad]"),
]


def as_text(value):
    """h5py returns fixed-length strings as bytes (or numpy bytes): decode."""
    if isinstance(value, np.ndarray) and value.shape == ():
        value = value[()]
    if isinstance(value, (bytes, np.bytes_)):
        return value.decode("utf-8", errors="replace")
    return str(value)


def attr(obj, name, default=None):
    """An attribute of an HDF5 object, or default when it (or obj) is absent."""
    if obj is None:
        return default
    try:
        if name in obj.attrs:
            return obj.attrs[name]
    except (KeyError, OSError):
        pass
    return default


def group(f, path):
    try:
        return f[path] if path in f else None
    except (KeyError, OSError):
        return None


def scalar(f, path):
    """A scalar dataset's value as a float, or None."""
    ds = group(f, path)
    if ds is None:
        return None
    try:
        return float(np.asarray(ds[()]).reshape(-1)[0])
    except (TypeError, ValueError, IndexError):
        return None


def draw_snapshots(ax, r, proj_z=None, cmap="viridis", lw=1.2, colorbar=True, fig=None):
    """Draw the snapshots r (frames, points, 3) on a 3-D axes, with their (x, y)
    projections on the plane z = proj_z below the filament.  Returns the
    ScalarMappable of the time colours (time over the period, frame k at k/frames)."""
    r = np.asarray(r, dtype=float)
    frames = r.shape[0]
    zmin, zmax = float(np.min(r[..., 2])), float(np.max(r[..., 2]))
    height = max(zmax - zmin, 1e-12)
    if proj_z is None:
        proj_z = zmin - 0.3 * height
    norm = Normalize(vmin=0.0, vmax=1.0)
    cmapf = plt.get_cmap(cmap)
    for k in range(frames):
        c = cmapf(norm(k / frames))
        x, y, z = r[k, :, 0], r[k, :, 1], r[k, :, 2]
        ax.plot(x, y, z, color=c, lw=lw)
        ax.plot(x, y, np.full_like(z, proj_z), color=c, lw=0.7 * lw, alpha=0.8)
    # the rotation axis and the anchor
    ax.plot([0, 0], [0, 0], [proj_z, zmax], color="0.4", lw=0.8, ls=":")
    ax.scatter([r[0, 0, 0]], [r[0, 0, 1]], [r[0, 0, 2]], color="k", s=12, depthshade=False)
    # x and y share one scale; z (about 1) is drawn shorter than to scale so
    # that the transverse shape (of order psi L or less) stays readable
    xy = max(float(np.max(np.abs(r[..., :2]))), 1e-3) * 1.05
    ax.set_xlim(-xy, xy)
    ax.set_ylim(-xy, xy)
    ax.set_zlim(proj_z, zmax)
    try:
        ax.set_box_aspect((1.0, 1.0, 1.5))
    except AttributeError:  # matplotlib < 3.3
        pass
    for a in (ax.xaxis, ax.yaxis, ax.zaxis):
        a.set_major_locator(MaxNLocator(4))
    ax.set_xlabel(r"$x/L$")
    ax.set_ylabel(r"$y/L$")
    ax.set_zlabel(r"$z/L$")
    sm = cm.ScalarMappable(norm=norm, cmap=cmapf)
    sm.set_array([])
    if colorbar and fig is not None:
        cb = fig.colorbar(sm, ax=ax, shrink=0.55, pad=0.12)
        cb.set_label(r"$t/T$ (one period)")
    return sm


def read_shape(f):
    """/shape/r, or the last period of /series/r if a rod run wrote only that."""
    ds = group(f, "/shape/r")
    if ds is not None:
        return np.asarray(ds[...], dtype=float), "/shape/r"
    ds = group(f, "/series/r")
    if ds is not None:
        r = np.asarray(ds[...], dtype=float)
        return r[-min(30, r.shape[0]):], "/series/r (last frames)"
    return None, None


def info_lines(f):
    """The text box: parameters of /params and observables of /observables."""
    lines = []
    params = group(f, "/params")
    model = attr(f, "model")
    if model is not None:
        lines.append("model: " + as_text(model))
    sp = attr(params, "sp")
    if sp is not None:
        lines.append(r"$Sp = %.4g$" % float(sp))
    psi = attr(params, "psi_deg")
    if psi is not None:
        lines.append(r"$\psi = %.4g^\circ$" % float(psi))
    ecc = attr(params, "eccentricity_over_length")
    if ecc is not None:
        lines.append(r"$\delta_o/L = %.4g$" % float(ecc))
    obs = [(label, scalar(f, "/observables/" + name)) for name, label in OBSERVABLES]
    obs = [(label, v) for label, v in obs if v is not None]
    if obs and lines:
        lines.append("")
    for label, v in obs:
        lines.append("%s = %.4g" % (label, v))
    return lines


def title_of(f, path):
    scene = group(f, "/scene")
    src = attr(scene, "source")
    if src is not None and as_text(src).strip():
        return as_text(src)
    return os.path.basename(path)


def plot_run(inp, out):
    import h5py

    with h5py.File(inp, "r") as f:
        r, where = read_shape(f)
        if r is None:
            raise ValueError("%s: no /shape/r (nor /series/r) to plot" % inp)
        if r.ndim != 3 or r.shape[2] != 3 or r.shape[0] < 1 or r.shape[1] < 2:
            raise ValueError("%s: %s has shape %s, expected (frames, points, 3)" % (inp, where, r.shape))
        lines = info_lines(f)
        title = title_of(f, inp)

    fig = plt.figure(figsize=(8.0, 7.0))
    ax = fig.add_axes([0.0, 0.02, 0.66, 0.9], projection="3d")
    draw_snapshots(ax, r, fig=None, colorbar=False)
    ax.view_init(elev=18, azim=-60)
    cax = fig.add_axes([0.70, 0.08, 0.02, 0.35])
    norm = Normalize(vmin=0.0, vmax=1.0)
    cb = fig.colorbar(cm.ScalarMappable(norm=norm, cmap=plt.get_cmap("viridis")), cax=cax)
    cb.set_label(r"$t/T$ (snapshot time over one period)")
    fig.text(0.70, 0.9, "\n".join(lines) if lines else "(no observables)",
             va="top", ha="left", fontsize=10,
             bbox=dict(boxstyle="round", facecolor="white", edgecolor="0.6"))
    fig.suptitle("%s\n%d snapshots over one period (lab frame), their $(x,y)$ projections below\n"
                 "(x, y and z not to the same scale)" % (title, r.shape[0]), fontsize=11)
    fig.savefig(out, dpi=130)
    plt.close(fig)


def main(argv):
    if len(argv) != 3 or argv[1] in ("-h", "--help"):
        sys.stderr.write("usage: %s IN.h5 OUT.png\n" % os.path.basename(argv[0]))
        return 0 if len(argv) == 2 and argv[1] in ("-h", "--help") else 2
    try:
        plot_run(argv[1], argv[2])
    except (OSError, ValueError) as e:
        sys.stderr.write("plot_run: %s\n" % e)
        return 1
    sys.stderr.write("wrote %s\n" % argv[2])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
