"""whirl from Python: the commands of the whirl program as functions.

A ctypes binding of libwhirl.so (its flat entry points, include/whirl/api.h);
nothing beyond Debian's python3-numpy (and python3-h5py for read()).

    import whirl
    t = whirl.linear(psi=15, slenderness=100, eccentricity=0, sp="0.1:1e4:50")
    t["Fz"]                       # numpy array, one value per Sp
    whirl.steady(psi=15, sp=[1, 10, 100], segments=100)
    whirl.continuation(psi=15, sp=(1, 1e3), folds=True)
    whirl.run("scenes/default.ini", "out.h5", **{"drive.rpm": 3})
    f = whirl.read("out.h5"); f["observables"]["Fz"].units

Every option --foo-bar of `whirl CMD` is the keyword foo_bar of the function
CMD (continue: continuation), with the same default and unit (psi in
degrees).  Each returns a dict of numpy arrays keyed by the column names the
command prints, holding the same numbers.  Failures raise whirl.Error (a
RuntimeError) with whirl's one-line message; bad input has status "EINVAL".

The library is found from the environment variable WHIRL_LIB (a path to the
file), else beside the installed module (PREFIX/lib, the module being in
PREFIX/lib/python3/dist-packages/whirl), else in the build tree
(lib/ of the repository holding src/python/whirl), else by the dynamic
loader under its soname.
"""

import ctypes
import math
import os

import numpy as np

__all__ = ["Error", "linear", "steady", "continuation", "run", "read", "sp_values",
           "COLUMNS", "__version__"]

_SONAME = "libwhirl.so.0"

# The columns the commands print (whirl/tsv.h).
COLUMNS = ("Sp", "Fz", "Tz", "Txy", "delta", "dtheta")
_PINNED = COLUMNS + ("tilt_deg", "Txy_applied", "growth", "frequency", "stable")
_BRANCH = COLUMNS + ("stable",)

_STATUS = {1: "EINVAL", 2: "ENOMEM", 3: "EIO", 4: "ENUMERIC", 5: "ENOTFOUND", 6: "EINTR"}
_EINVAL = 1


class Error(RuntimeError):
    """A failure of whirl: str(e) is its message (whirl_error_message());
    e.status is its kind ("EINVAL" for bad input, "ENUMERIC" for a solver
    that failed, ...), e.code the library's status code."""

    def __init__(self, message, code=_EINVAL):
        super().__init__(message)
        self.code = code
        self.status = _STATUS.get(code, str(code))


def _library_path():
    env = os.environ.get("WHIRL_LIB")
    if env:
        return env
    up = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                       os.pardir, os.pardir, os.pardir))
    for cand in (os.path.join(up, _SONAME), os.path.join(up, "lib", _SONAME)):
        if os.path.exists(cand):
            return cand
    return _SONAME


class _Problem(ctypes.Structure):
    _fields_ = [("psi_deg", ctypes.c_double), ("slenderness", ctypes.c_double),
                ("drag_ratio", ctypes.c_double), ("eccentricity", ctypes.c_double),
                ("segments", ctypes.c_int), ("twist", ctypes.c_int)]


_D = ctypes.POINTER(ctypes.c_double)
_I = ctypes.POINTER(ctypes.c_int)
_P = ctypes.POINTER(_Problem)


def _load():
    path = _library_path()
    try:
        lib = ctypes.CDLL(path)
    except OSError as e:
        raise ImportError("whirl: cannot load the library %s (%s); set WHIRL_LIB to the path "
                          "of libwhirl.so.0" % (path, e)) from None
    sig = {
        "whirl_error_message": (ctypes.c_char_p, []),
        "whirl_api_version": (ctypes.c_char_p, []),
        "whirl_api_linear": (ctypes.c_int, [_P, _D, ctypes.c_int, _D]),
        "whirl_api_linear_folds": (ctypes.c_int, [_P, ctypes.c_double, ctypes.c_double, _D,
                                                  ctypes.c_int, _I]),
        "whirl_api_linear_cusp": (ctypes.c_int, [_P, _D, _D]),
        "whirl_api_steady": (ctypes.c_int, [_P, _D, ctypes.c_int, _D, _I]),
        "whirl_api_steady_pinned": (ctypes.c_int, [_P, _D, _D, ctypes.c_int, _D]),
        "whirl_api_continuation": (ctypes.c_int, [_P, ctypes.c_double, ctypes.c_double,
                                                  ctypes.c_int, ctypes.c_int,
                                                  ctypes.POINTER(_D), _I]),
        "whirl_api_free": (None, [ctypes.c_void_p]),
        "whirl_scene_range": (ctypes.c_char_p, [ctypes.c_char_p, _D, _D, _I, _I]),
        "whirl_scene_range_value": (ctypes.c_double, [ctypes.c_double, ctypes.c_double,
                                                      ctypes.c_int, ctypes.c_int]),
        "whirl_api_run": (ctypes.c_int, [ctypes.c_char_p, ctypes.c_char_p,
                                         ctypes.POINTER(ctypes.c_char_p), ctypes.c_int,
                                         ctypes.c_int, ctypes.c_char_p, _D]),
    }
    for name, (res, args) in sig.items():
        fn = getattr(lib, name)
        fn.restype = res
        fn.argtypes = args
    return lib, path


_lib, LIBRARY = _load()
__version__ = _lib.whirl_api_version().decode()


def _check(status):
    if status != 0:
        raise Error(_lib.whirl_error_message().decode(errors="replace"), status)


def _ptr(a):
    return a.ctypes.data_as(_D)


def _number(name, v):
    try:
        x = float(v)
    except (TypeError, ValueError):
        raise Error("%s: %r is not a number" % (name, v)) from None
    return x


def _integer(name, v):
    x = _number(name, v)
    if not (math.isfinite(x) and x == int(x) and abs(x) < 2**31):
        raise Error("%s: %r is not an integer" % (name, v))
    return int(x)


def _problem(psi, slenderness, drag_ratio, eccentricity, segments=100, no_twist=False):
    ratio = 0.0
    if drag_ratio is not None:
        ratio = _number("drag_ratio", drag_ratio)
        if not ratio > 0:  # 0 would mean "from slenderness" to the library
            raise Error("drag_ratio: %g must be > 0" % ratio)
    return _Problem(_number("psi", psi), _number("slenderness", slenderness), ratio,
                    _number("eccentricity", eccentricity), _integer("segments", segments),
                    0 if no_twist else 1)


def _parse_range(text):
    """MIN:MAX:COUNT, MIN:MAX or X as the commands read --sp (the library's
    whirl_scene_range: the same rule and message): (min, max, count, parts)."""
    lo, hi = ctypes.c_double(), ctypes.c_double()
    count, parts = ctypes.c_int(), ctypes.c_int()
    why = _lib.whirl_scene_range(str(text).encode(), ctypes.byref(lo), ctypes.byref(hi),
                                 ctypes.byref(count), ctypes.byref(parts))
    if why is not None:
        raise Error("sp: '%s': %s" % (text, why.decode(errors="replace")))
    return lo.value, hi.value, count.value, parts.value


def sp_values(lo, hi, count):
    """COUNT log-spaced values from lo to hi, exactly those of the commands'
    --sp lo:hi:COUNT (whirl_scene_range_value)."""
    count = int(count)
    if count <= 1:
        return np.array([float(lo)], dtype=float)
    return np.array([_lib.whirl_scene_range_value(float(lo), float(hi), count, i)
                     for i in range(count)], dtype=float)


def _sp_array(sp, name="sp"):
    if isinstance(sp, str):
        lo, hi, count, _ = _parse_range(sp)
        return sp_values(lo, hi, count)
    try:
        a = np.ascontiguousarray(np.atleast_1d(np.asarray(sp, dtype=float)).ravel())
    except (TypeError, ValueError):
        raise Error("%s: %r is not a number or an array of numbers" % (name, sp)) from None
    if a.size == 0:
        raise Error("%s: no values" % name)
    return a


def _sp_interval(sp):
    if isinstance(sp, str):
        lo, hi, _, parts = _parse_range(sp)
        if parts == 3 or not hi > lo:
            raise Error("sp: give MIN:MAX with MIN < MAX")
        return lo, hi
    try:
        lo, hi = (float(x) for x in sp)
    except (TypeError, ValueError):
        raise Error("sp: %r: give (MIN, MAX) or 'MIN:MAX'" % (sp,)) from None
    return lo, hi


def _table(rows, names):
    out = {}
    for j, name in enumerate(names):
        col = np.array(rows[:, j])
        out[name] = col.astype(np.int64) if name == "stable" else col
    return out


def linear(psi=15, slenderness=100, eccentricity=0, sp="0.1:1e4:50", drag_ratio=None,
           folds=False, cusp=False):
    """`whirl linear`: the seed's linear model.  sp: a number, an array, or
    the command's 'MIN:MAX:COUNT'.  folds: the local extrema of Tz(Sp) in
    [min(sp), max(sp)]; cusp: {psi_deg, E_c, Sp_c}.  Returns a dict of
    arrays Sp Fz Tz Txy delta dtheta."""
    pb = _problem(psi, slenderness, drag_ratio, eccentricity)
    if folds and cusp:
        raise Error("folds: folds and cusp exclude each other")
    if cusp:
        ec, spc = ctypes.c_double(), ctypes.c_double()
        _check(_lib.whirl_api_linear_cusp(ctypes.byref(pb), ctypes.byref(ec), ctypes.byref(spc)))
        return {"psi_deg": np.array([pb.psi_deg]), "E_c": np.array([ec.value]),
                "Sp_c": np.array([spc.value])}
    s = _sp_array(sp)
    if folds:
        cap = 16
        rows = np.zeros((cap, len(COLUMNS)))
        n = ctypes.c_int()
        _check(_lib.whirl_api_linear_folds(ctypes.byref(pb), float(s.min()), float(s.max()),
                                           _ptr(rows), cap, ctypes.byref(n)))
        return _table(rows[:n.value], COLUMNS)
    rows = np.zeros((s.size, len(COLUMNS)))
    _check(_lib.whirl_api_linear(ctypes.byref(pb), _ptr(s), s.size, _ptr(rows)))
    return _table(rows, COLUMNS)


def steady(psi=15, slenderness=100, eccentricity=0, sp="0.1:1e4:50", drag_ratio=None,
           segments=100, no_twist=False, actuation="speed", txy=None):
    """`whirl steady`: the rod's steady states at each Sp, in the order
    given (each Newton solve from the last state).  actuation="A" (needs
    no_twist=True): the pinned rod under the transverse couple the linear
    model needs for psi, or under the amplitudes txy at one Sp; then the
    extra columns tilt_deg Txy_applied growth frequency stable."""
    pb = _problem(psi, slenderness, drag_ratio, eccentricity, segments, no_twist)
    if actuation not in ("speed", "A"):
        raise Error("actuation: '%s': speed or A" % (actuation,))
    s = _sp_array(sp)
    if actuation == "speed":
        if txy is not None:
            raise Error("txy: needs actuation A")
        rows = np.zeros((s.size, len(COLUMNS)))
        _check(_lib.whirl_api_steady(ctypes.byref(pb), _ptr(s), s.size, _ptr(rows), None))
        return _table(rows, COLUMNS)
    amp = None
    if txy is not None:
        amp = _sp_array(txy, "txy")
        if s.size != 1:
            raise Error("txy: needs one sp value")
        s = np.full(amp.size, s[0])
    rows = np.zeros((s.size, len(_PINNED)))
    _check(_lib.whirl_api_steady_pinned(ctypes.byref(pb), _ptr(s),
                                        None if amp is None else _ptr(amp), s.size, _ptr(rows)))
    return _table(rows, _PINNED)


def continuation(psi=15, slenderness=100, eccentricity=0, sp="0.1:1e4", drag_ratio=None,
                 segments=100, no_twist=False, linear=False, folds=False):
    """`whirl continue`: the branch of steady states traced from min to max
    of sp ((MIN, MAX) or 'MIN:MAX') through the folds of Tz(Sp), with its
    stability under torque control (column stable); linear: the linear
    model instead; folds: the folds alone."""
    pb = _problem(psi, slenderness, drag_ratio, eccentricity, segments, no_twist)
    lo, hi = _sp_interval(sp)
    rows = _D()
    n = ctypes.c_int()
    _check(_lib.whirl_api_continuation(ctypes.byref(pb), lo, hi, int(bool(linear)),
                                       int(bool(folds)), ctypes.byref(rows), ctypes.byref(n)))
    try:
        a = np.ctypeslib.as_array(rows, shape=(n.value, len(_BRANCH))).copy() if n.value \
            else np.zeros((0, len(_BRANCH)))
    finally:
        _lib.whirl_api_free(rows)
    return _table(a, _BRANCH)


def _value_text(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        return repr(float(v))
    return str(v)


def run(scene, out=None, overrides=None, force=False, **more):
    """`whirl run SCENE -o OUT --set KEY=VALUE ...`: run the scene file and
    write its HDF5 file to out (None: no file).  Overrides are the --set
    keys, as a dict and/or keywords: run(s, o, {"numerics.t_end": 10}) or
    run(s, o, **{"drive.rpm": 3}).  force: past the 8 GiB / 16 GiB limits.
    Returns the final observables (one row: Sp Fz Tz Txy delta dtheta)."""
    sets = dict(overrides or {})
    sets.update(more)
    items = ["%s=%s" % (k, _value_text(v)) for k, v in sets.items()]
    arr = (ctypes.c_char_p * max(1, len(items)))(*[s.encode() for s in items])
    command = "whirl.run(%r, %r%s)" % (os.fspath(scene), None if out is None else os.fspath(out),
                                       "".join(", %s" % s for s in items))
    row = np.zeros(len(COLUMNS))
    _check(_lib.whirl_api_run(os.fsencode(scene), None if out is None else os.fsencode(out),
                              arr, len(items), int(bool(force)), command.encode(), _ptr(row)))
    return _table(row.reshape(1, -1), COLUMNS)


class Dataset(np.ndarray):
    """A dataset of a whirl file: a numpy array with .attrs (all its
    attributes, strings decoded), .units and .description."""

    def __new__(cls, data, attrs):
        obj = np.asarray(data).view(cls)
        obj.attrs = attrs
        return obj

    def __array_finalize__(self, obj):
        self.attrs = getattr(obj, "attrs", {})

    @property
    def units(self):
        return self.attrs.get("units")

    @property
    def description(self):
        return self.attrs.get("description")


class Group(dict):
    """A group of a whirl file: a dict of its members, with .attrs."""

    def __init__(self, attrs):
        super().__init__()
        self.attrs = attrs


def _attrs(obj):
    out = {}
    for k, v in obj.attrs.items():
        if isinstance(v, bytes):
            v = v.decode(errors="replace")
        elif isinstance(v, np.ndarray) and v.shape == () and isinstance(v.item(), bytes):
            v = v.item().decode(errors="replace")
        out[k] = v
    return out


def read(path):
    """The content of a whirl HDF5 file (docs/output.md) as nested Groups
    (dicts with .attrs) of Datasets (numpy arrays with .units,
    .description and .attrs); the root's attributes in .attrs."""
    import h5py

    def walk(g):
        grp = Group(_attrs(g))
        for name, obj in g.items():
            if isinstance(obj, h5py.Group):
                grp[name] = walk(obj)
            else:
                grp[name] = Dataset(obj[()], _attrs(obj))
        return grp

    try:
        f = h5py.File(path, "r")
    except OSError as e:
        raise Error("%s: cannot read (%s)" % (path, e), 3) from None
    with f:
        return walk(f)
