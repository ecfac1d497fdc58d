#!/bin/sh
# cli_xdmf.sh: the XDMF files beside rod runs (with and without twist) and
# linear --shape files are of the form both of ParaView's XDMF readers load
# (make check-paraview loads them in ParaView itself): every Format="HDF"
# DataItem names an existing dataset of the HDF5 file with the declared
# Dimensions, no HyperSlab, an explicit two-node connectivity in range, one
# Grid per stored frame with its Time; each frame's arrays hold that frame of
# /series (or /shape), and the radius is /params radius/length.
. tests/lib_cli.sh
PY=/usr/bin/python3

RUN="--set rod.segments=20 --set numerics.t_end=60 --set output.interval=5"
expect "rod run" 0 $BIN run scenes/default.ini -o "$TMPD/rod.h5" $RUN
expect "rod run with twist" 0 $BIN run scenes/default.ini -o "$TMPD/twist.h5" $RUN \
  --set rod.twist=true
expect "steady states" 0 $BIN steady --sp 1:100:3 --segments 20 -o "$TMPD/states.h5"
expect "linear --shape" 0 $BIN linear --shape --sp 10 --frames 12 --points 31 -o "$TMPD/shape.h5"

# validate FILE.xmf KIND: prints one "ok"/"FAIL" line per check
validate() {
  $PY - "$1" "$2" <<'PY'
import os, sys
import xml.etree.ElementTree as ET
import h5py, numpy as np

xmf, kind = sys.argv[1], sys.argv[2]
fails = []
def check(ok, msg):
    print(("ok   " if ok else "FAIL ") + "%s: %s" % (os.path.basename(xmf), msg))
    if not ok:
        fails.append(msg)

root = ET.parse(xmf).getroot()
items = list(root.iter("DataItem"))
check(items and all(i.get("ItemType", "Uniform") != "HyperSlab" and
                    i.get("Type") != "HyperSlab" for i in items), "no HyperSlab DataItem")
check(all(i.get("Format") == "HDF" for i in items), "every DataItem is Format=HDF")
h5files = {i.text.strip().split(":", 1)[0] for i in items}
check(len(h5files) == 1 and "/" not in next(iter(h5files)),
      "one HDF5 file, named by its base name: %s" % sorted(h5files)[:3])
if len(h5files) != 1 or fails:
    print("RESULT %d" % len(fails))  # nothing more can be checked
    sys.exit(0)
h5 = os.path.join(os.path.dirname(xmf), next(iter(h5files)))
f = h5py.File(h5, "r")
bad = []
for i in items:
    path = i.text.strip().split(":", 1)[1]
    dims = tuple(int(d) for d in i.get("Dimensions").split())
    if path not in f or f[path].shape != dims:
        bad.append((path, dims, f[path].shape if path in f else None))
check(not bad, "every HDF path exists with the declared Dimensions %s" % bad[:3])

group = {"shape": "/shape", "states": "/states"}.get(kind, "/series")
r = f[group + "/r"][...]
times = (np.arange(r.shape[0], dtype=float) if kind == "states"
         else f[group + ("/time" if kind != "shape" else "/t")][...])
T, P = r.shape[0], r.shape[1]
coll = root.find("Domain/Grid")
check(coll is not None and coll.get("GridType") == "Collection" and
      coll.get("CollectionType") == "Temporal", "a temporal collection")
grids = coll.findall("Grid")
check(len(grids) == T, "%d grids for %d frames" % (len(grids), T))
tv = [float(g.find("Time").get("Value")) for g in grids]
check(len(tv) == T and np.array_equal(np.array(tv), times), "grid k's Time is frame k's time")

def data(item):
    return f[item.text.strip().split(":", 1)[1]][...]

topo_ok = geo_ok = True
arrays, types = {}, {}
for k, g in enumerate(grids):
    t = g.find("Topology")
    c = t.find("DataItem")
    conn = data(c) if c is not None else None
    topo_ok &= (t.get("TopologyType") == "Polyline" and t.get("NodesPerElement") == "2" and
                conn is not None and conn.shape == (P - 1, 2) and
                int(t.get("NumberOfElements")) == P - 1 and
                conn.min() >= 0 and conn.max() < P and
                np.array_equal(conn, np.stack([np.arange(P - 1), np.arange(1, P)], axis=1)))
    geo_ok &= np.array_equal(data(g.find("Geometry/DataItem")), r[k])
    for a in g.findall("Attribute"):
        arrays.setdefault(a.get("Name"), []).append((k, a.get("Center"), data(a.find("DataItem"))))
        types.setdefault(a.get("Name"), set()).add(a.get("AttributeType"))
check(topo_ok, "every grid: two-node Polyline cells with connectivity j, j+1 in range [0, %d)" % P)
check(geo_ok, "grid k's geometry is %s/r[k]" % group)

def frames_of(name, centre, src):
    got = arrays.get(name, [])
    ok = len(got) == T and all(c == centre and np.array_equal(v, src[k]) for k, c, v in got)
    check(ok, "%s: %s array, grid k's values are frame k's" % (name, centre))

if kind == "shape":
    check(sorted(arrays) == [], "no arrays (a shape file has /shape/r only): %s" % sorted(arrays))
else:
    frames_of("tension", "Cell", f[group + "/tension"][...])
    want = ["curvature", "radius", "tension", "velocity"] + (["twist"] if kind == "twist" else [])
    if kind == "twist":
        frames_of("twist", "Cell", f[group + "/twist"][...])
    # the curvature and the lab velocity: point arrays of N+1 values (and
    # N+1 x 3, a Vector), the shapes of the HDF5 datasets per frame
    kap, vel = f[group + "/curvature"], f[group + "/velocity"]
    check(kap.shape == (T, P) and vel.shape == (T, P, 3),
          "%s/curvature %s and velocity %s are [frame][node](xyz)" % (group, kap.shape, vel.shape))
    frames_of("curvature", "Node", kap[...])
    frames_of("velocity", "Node", vel[...])
    check(types.get("curvature") == {"Scalar"} and types.get("velocity") == {"Vector"},
          "curvature a Scalar, velocity a Vector: %s" % types)
    a_over_l = (f["/params"].attrs["radius_over_length"] if kind == "states" else
                f["/params"].attrs["radius"] / f["/params"].attrs["length"])
    rad = arrays.get("radius", [])
    check(len(rad) == T and all(c == "Node" and v.shape == (P,) and np.all(v == a_over_l)
                                for k, c, v in rad),
          "radius: Node array, a/L = %g at every point" % a_over_l)
    check(set(want) <= set(arrays), "arrays %s include %s" % (sorted(arrays), want))
print("RESULT %d" % len(fails))
PY
}

for k in rod twist states shape; do
  if [ -f "$TMPD/$k.xmf" ]; then
    validate "$TMPD/$k.xmf" "$k" >"$TMPD/$k.val" 2>&1
    while IFS= read -r line; do
      case $line in
        "ok   "*) ok "${line#ok   }" ;;
        "FAIL "*) bad "${line#FAIL }" "not so" ;;
        RESULT*) ;;
        *) bad "$k.xmf validator" "$line" ;;
      esac
    done <"$TMPD/$k.val"
    grep -q '^RESULT' "$TMPD/$k.val" || bad "$k.xmf validator" "no RESULT line (crashed)"
  else
    bad "$k.xmf written" "no $TMPD/$k.xmf"
  fi
done
finish
