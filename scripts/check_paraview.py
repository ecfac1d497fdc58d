"""check_paraview.py: does ParaView read whirl's XDMF file as the HDF5 file says?

    xvfb-run -a pvpython scripts/check_paraview.py OUT.xmf OUT.png

Loads OUT.xmf with ParaView's XDMF3 readers (Xdmf3ReaderS, Xdmf3ReaderT) and
its legacy XDMF reader (XDMFReader) and checks, for each, against the HDF5
file the XDMF file names (read with /usr/bin/python3 and h5py, see
`expect`): the number of time steps and their values, and at the first, a
middle and the last time the number of points and cells, the point and cell
arrays present, and the range of every array against the range of its
frame in the HDF5 file.  Then Extract Surface (the readers give an
unstructured grid, Tube takes polydata) and a Tube filter with the radius array (by
absolute scalar: the tube's radius is a/L, the geometry's unit), coloured by
tension, rendered at the last time to OUT.png.  Prints one line per check
("ok ..." / "FAIL ..."), exits 1 on any failure, 2 on bad arguments.

`python3 check_paraview.py --expect OUT.xmf` (no ParaView) prints the
expected values as JSON: what the pvpython run compares with.
"""
import json
import os
import subprocess
import sys

# The arrays whirl's XDMF files may show: name -> (centre, dataset under the
# frames' group, components); radius is /xdmf/radius, the same every frame.
ARRAYS = {
    "tension": ("CELLS", "tension", 1),
    "twist": ("CELLS", "twist", 1),
    "curvature": ("POINTS", "curvature", 1),
    "velocity": ("POINTS", "velocity", 3),
}
READERS = ("Xdmf3ReaderS", "Xdmf3ReaderT", "XDMFReader")
# ParaView reads the doubles as they are: ranges agree to rounding only of
# the printing (none here; both sides are float64), so 1e-12 relative.
RTOL = 1e-12


def usage(msg):
    sys.stderr.write("check_paraview.py: %s\n" % msg)
    sys.exit(2)


def expect(xmf):
    """What the HDF5 file behind xmf holds (run under /usr/bin/python3)."""
    import xml.etree.ElementTree as ET

    import h5py
    import numpy as np

    root = ET.parse(xmf).getroot()
    item = root.find(".//Geometry/DataItem")
    h5name = item.text.strip().split(":")[0]
    h5path = os.path.join(os.path.dirname(os.path.abspath(xmf)), h5name)
    with h5py.File(h5path, "r") as f:
        group = "/series" if "/series/r" in f else "/shape"
        r = f[group + "/r"]
        times = f[group + ("/time" if group == "/series" else "/t")][...]
        nframes, npoints = r.shape[0], r.shape[1]
        out = {"h5": h5path, "times": [float(t) for t in times], "points": int(npoints),
               "cells": int(npoints - 1), "frames": {}, "point_arrays": [], "cell_arrays": [],
               "components": {}}
        names = [n for n, (c, d, k) in ARRAYS.items() if group + "/" + d in f]
        if "/xdmf/radius" in f:
            names.append("radius")
        for n in names:
            centre = ARRAYS[n][0] if n in ARRAYS else "POINTS"
            out["components"][n] = ARRAYS[n][2] if n in ARRAYS else 1
            out["point_arrays" if centre == "POINTS" else "cell_arrays"].append(n)
        for k in sorted({0, nframes // 2, nframes - 1}):
            ranges = {}
            for n in names:
                if n == "radius":
                    v = f["/xdmf/radius"][...]
                else:
                    v = f[group + "/" + ARRAYS[n][1]][k]
                if v.ndim == 2:  # vectors: ParaView's range is of the magnitude
                    v = np.linalg.norm(v, axis=1)
                ranges[n] = [float(v.min()), float(v.max())]
            out["frames"][str(k)] = ranges
    return out


def close(a, b):
    return abs(a - b) <= RTOL * max(abs(a), abs(b), 1e-300)


def check_reader(pv, name, xmf, exp, report):
    """Load xmf with reader `name`; report(ok, message) for each check."""
    if name == "XDMFReader":
        reader = pv.XDMFReader(FileNames=[xmf])
    else:
        reader = getattr(pv, name)(FileName=[xmf])
    steps = list(reader.TimestepValues) if reader.TimestepValues else []
    want = exp["times"]
    report(len(steps) == len(want), "%s: %d time steps (HDF5: %d)" % (name, len(steps), len(want)))
    report(len(steps) == len(want) and all(close(a, b) for a, b in zip(steps, want)),
           "%s: time values equal /series/time" % name)
    for key, ranges in sorted(exp["frames"].items(), key=lambda kv: int(kv[0])):
        k = int(key)
        if k >= len(steps):
            report(False, "%s: no time step %d" % (name, k))
            continue
        reader.UpdatePipeline(steps[k])
        info = reader.GetDataInformation()
        npts, ncells = info.GetNumberOfPoints(), info.GetNumberOfCells()
        report(npts == exp["points"], "%s: t[%d] %d points (HDF5: %d)" % (name, k, npts, exp["points"]))
        report(ncells == exp["cells"], "%s: t[%d] %d cells (HDF5: %d)" % (name, k, ncells, exp["cells"]))
        for centre, data, names in (("POINTS", reader.PointData, exp["point_arrays"]),
                                    ("CELLS", reader.CellData, exp["cell_arrays"])):
            have = set(data.keys())
            report(set(names) <= have, "%s: t[%d] %s arrays %s (HDF5: %s)"
                   % (name, k, centre.lower(), sorted(have), sorted(names)))
            # a rod run's point arrays: curvature, velocity (3 components:
            # the lab velocity) and radius; its cells: tension (and twist)
            report(len(have) == len(names), "%s: t[%d] %d %s arrays (HDF5: %d)"
                   % (name, k, len(have), centre.lower(), len(names)))
            for n in sorted(set(names) & have):
                nc, want = data[n].GetNumberOfComponents(), exp["components"][n]
                report(nc == want, "%s: t[%d] %s has %d components (HDF5: %d)"
                       % (name, k, n, nc, want))
            for n in names:
                if n not in have:
                    continue
                comp = -1 if data[n].GetNumberOfComponents() > 1 else 0
                got = data[n].GetRange(comp)
                lo, hi = ranges[n]
                report(close(got[0], lo) and close(got[1], hi),
                       "%s: t[%d] %s range [%.6g, %.6g] (HDF5: [%.6g, %.6g])"
                       % (name, k, n, got[0], got[1], lo, hi))
    return reader, steps


def render(pv, reader, steps, png, exp):
    # the readers give an unstructured grid; Tube takes polydata
    surface = pv.ExtractSurface(Input=reader)
    tube = pv.Tube(Input=surface)
    if "radius" in exp["point_arrays"]:
        tube.Scalars = ["POINTS", "radius"]
        tube.VaryRadius = "By Absolute Scalar"
    else:  # a linear --shape file: no radius (no scene), a fixed one
        tube.Radius = 0.01
    tube.NumberofSides = 16
    view = pv.GetActiveViewOrCreate("RenderView")
    view.ViewSize = [800, 600]
    view.ViewTime = steps[-1]
    display = pv.Show(tube, view)
    if "tension" in exp["cell_arrays"]:
        pv.ColorBy(display, ("CELLS", "tension"))
        display.RescaleTransferFunctionToDataRange(True, False)
        display.SetScalarBarVisibility(view, True)
    view.CameraPosition = [2.5, -2.5, 1.2]
    view.CameraFocalPoint = [0, 0, 0.5]
    view.CameraViewUp = [0, 0, 1]
    view.ResetCamera()
    pv.Render(view)
    pv.SaveScreenshot(png, view, ImageResolution=[800, 600])
    return tube


def png_colours(png):
    """Distinct colours of the PNG (vtkPNGReader): a blank render has one or two."""
    from vtkmodules.vtkIOImage import vtkPNGReader
    from vtkmodules.util.numpy_support import vtk_to_numpy

    rd = vtkPNGReader()
    rd.SetFileName(png)
    rd.Update()
    img = vtk_to_numpy(rd.GetOutput().GetPointData().GetScalars())
    return len({tuple(p) for p in img.reshape(len(img), -1).tolist()})


def main(argv):
    if len(argv) == 3 and argv[1] == "--expect":
        print(json.dumps(expect(argv[2])))
        return 0
    if len(argv) != 3:
        usage("usage: pvpython check_paraview.py FILE.xmf OUT.png")
    xmf, png = os.path.abspath(argv[1]), argv[2]
    if not os.path.isfile(xmf):
        usage("%s: no such file" % argv[1])
    try:
        got = subprocess.run(["/usr/bin/python3", os.path.abspath(__file__), "--expect", xmf],
                             check=True, capture_output=True, text=True)
    except subprocess.CalledProcessError as e:
        usage("%s: cannot read its HDF5 file: %s" % (argv[1], e.stderr.strip().splitlines()[-1:]))
    exp = json.loads(got.stdout)
    import paraview.simple as pv

    failed = []

    def report(ok, msg):
        print(("ok   " if ok else "FAIL ") + msg)
        if not ok:
            failed.append(msg)

    last = None
    for name in READERS:
        reader, steps = check_reader(pv, name, xmf, exp, report)
        if name == "Xdmf3ReaderS":
            last = (reader, steps)
    if last is not None and last[1]:
        tube = render(pv, last[0], last[1], png, exp)
        info = tube.GetDataInformation()
        report(info.GetNumberOfCells() > 0 and set(exp["cell_arrays"]) <= set(tube.CellData.keys()),
               "Tube (%s): %d cells, cell arrays %s"
               % ("radius by absolute scalar" if "radius" in exp["point_arrays"] else "fixed radius",
                  info.GetNumberOfCells(), sorted(tube.CellData.keys())))
        # the tube, shaded and coloured by tension, gives many colours; an
        # empty view only the background (and the scalar bar's few)
        n = png_colours(png) if os.path.isfile(png) else 0
        report(n > 50, "rendered the tube%s at t = %g to %s (%d colours)"
               % (" coloured by tension" if "tension" in exp["cell_arrays"] else "",
                  last[1][-1], png, n))
    print("RESULT checks failed=%d" % len(failed))
    sys.stdout.flush()
    # ParaView's teardown under xvfb can die on an X error after the work is
    # done (GLXBadContext): leave without it, with the checks' status
    os._exit(1 if failed else 0)


if __name__ == "__main__":
    sys.exit(main(sys.argv))
