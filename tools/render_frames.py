#!/usr/bin/python3
"""Render frames of an elastic_sim VTU series as PNG figures.

    render_frames.py INPUT [-o OUTDIR] [--frames 0,45,90|all|last] [--size 1200x900]
                     [--camera iso|front|side] [--title TEXT]

INPUT is a .pvd collection, a directory containing one (or, failing that,
.vtu files, also in a frames/ subdirectory), or a single .vtu file.

Each picture shows the body's boundary as a light translucent grey skin and,
inside it, the tetrahedra coloured by their worst dihedral angle, as in the
figures of Klingner's dissertation:

    red     min < 10 deg or max > 165 deg
    orange  min < 20 deg or max > 150 deg
    yellow  min < 30 deg or max > 135 deg
    green   min < 40 deg or max > 120 deg
    (better tetrahedra are not drawn)

The angles come from the cell arrays elastic_sim writes (min_dihedral_deg,
max_dihedral_deg) when present, otherwise they are computed here. The camera
(parallel projection, z up) is fitted once to the union of the chosen frames'
bounds, so the pictures of one run are directly comparable. Output:
OUTDIR/frame_NNNN.png, NNNN = the frame's index in the series.

--frames takes "all" or a comma list of frame indices, "first", "last" and
ranges: "0,45,90", "0,last", "-1" (the last), "0:120:10" or "0:last:10"
(start:stop[:step], stop inclusive).

Uses only Debian packages: python3-vtk9, python3-numpy, python3-matplotlib.
Debian's VTK renders through X; without $DISPLAY the script starts its own
Xvfb (package xvfb) for the duration of the run.

Exit codes: 0 success, 1 runtime failure (missing packages, no X server,
unwritable output), 2 bad input (missing or unreadable file, no frames, bad
frame list or option).
"""

import argparse
import os
import re
import select
import subprocess
import sys
import xml.etree.ElementTree as ET

PROG = "render_frames.py"

# (name, colour, min bound, max bound): a tet belongs to the first class whose
# bounds it violates.
CLASSES = [
    ("red", (0.84, 0.09, 0.11), 10.0, 165.0),
    ("orange", (1.00, 0.50, 0.05), 20.0, 150.0),
    ("yellow", (0.98, 0.86, 0.15), 30.0, 135.0),
    ("green", (0.22, 0.66, 0.25), 40.0, 120.0),
]
SKIN_COLOUR = (0.80, 0.80, 0.82)
BACKGROUND = (1.0, 1.0, 1.0)
SUPERSAMPLE = 2  # render at 2x and average: antialiasing that works on any GL


class UserError(Exception):
    """Bad input: one message, exit code 2."""


class RuntimeFailure(Exception):
    """Environment or I/O failure: one message, exit code 1."""


# ----------------------------------------------------------------------------
# Input: which files, which frames
# ----------------------------------------------------------------------------

def step_from_name(path):
    m = re.search(r"(\d+)\.vtu$", os.path.basename(path))
    return int(m.group(1)) if m else None


def read_pvd(path):
    try:
        root = ET.parse(path).getroot()
    except (ET.ParseError, OSError) as e:
        raise UserError("%s: not a readable .pvd collection (%s)" % (path, e))
    base = os.path.dirname(os.path.abspath(path))
    frames = []
    for ds in root.iter("DataSet"):
        f = ds.get("file")
        if not f:
            continue
        t = ds.get("timestep")
        try:
            t = float(t) if t is not None else None
        except ValueError:
            t = None
        frames.append({"file": os.path.join(base, f), "time": t, "step": step_from_name(f)})
    if not frames:
        raise UserError("%s: the collection lists no frames" % path)
    return frames


def vtu_list(paths):
    paths = sorted(paths, key=lambda p: (step_from_name(p) is None, step_from_name(p) or 0, p))
    return [{"file": p, "time": None, "step": step_from_name(p)} for p in paths]


def resolve_input(inp):
    """Returns (frames, run name)."""
    if not os.path.exists(inp):
        raise UserError("%s: no such file or directory" % inp)
    if os.path.isdir(inp):
        pvds = sorted(f for f in os.listdir(inp) if f.endswith(".pvd"))
        if len(pvds) > 1:
            raise UserError("%s: several .pvd files (%s); name one" % (inp, ", ".join(pvds)))
        if pvds:
            return read_pvd(os.path.join(inp, pvds[0])), os.path.splitext(pvds[0])[0]
        for d in (inp, os.path.join(inp, "frames")):
            if os.path.isdir(d):
                vtus = [os.path.join(d, f) for f in os.listdir(d) if f.endswith(".vtu")]
                if vtus:
                    return vtu_list(vtus), os.path.basename(os.path.abspath(inp))
        raise UserError("%s: no .pvd or .vtu files in this directory" % inp)
    low = inp.lower()
    if low.endswith(".pvd"):
        return read_pvd(inp), os.path.splitext(os.path.basename(inp))[0]
    if low.endswith(".vtu"):
        name = os.path.splitext(os.path.basename(inp))[0]
        parent = os.path.dirname(os.path.abspath(inp))
        if os.path.basename(parent) == "frames":  # OUTDIR/frames/step_N.vtu: name the run too
            name = "%s \u2013 %s" % (os.path.basename(os.path.dirname(parent)), name)
        return vtu_list([inp]), name
    raise UserError("%s: expected a .pvd, a .vtu or a directory" % inp)


def parse_frames(spec, n):
    """Indices into a series of n frames, in the given order, without repeats."""
    spec = spec.strip()
    if spec == "all":
        return list(range(n))
    out = []

    def index(tok):
        if tok in ("first", "last"):
            return 0 if tok == "first" else n - 1
        try:
            i = int(tok)
        except ValueError:
            raise UserError("--frames: '%s' is not a frame index (use e.g. 0,45,90, 0:120:10, all or last)" % tok)
        j = i + n if i < 0 else i
        if not 0 <= j < n:
            raise UserError("--frames: frame %d does not exist (the series has %d frame%s: 0..%d)"
                            % (i, n, "" if n == 1 else "s", n - 1))
        return j

    for tok in spec.split(","):
        tok = tok.strip()
        if not tok:
            raise UserError("--frames: empty entry in '%s'" % spec)
        if ":" in tok:
            parts = tok.split(":")
            if len(parts) > 3:
                raise UserError("--frames: bad range '%s' (start:stop[:step])" % tok)
            a = index(parts[0]) if parts[0] else 0
            b = index(parts[1]) if parts[1] else n - 1
            s = 1
            if len(parts) == 3 and parts[2]:
                try:
                    s = int(parts[2])
                except ValueError:
                    raise UserError("--frames: bad step in range '%s'" % tok)
                if s <= 0:
                    raise UserError("--frames: the step of range '%s' must be positive" % tok)
            if b < a:
                raise UserError("--frames: empty range '%s'" % tok)
            idx = list(range(a, b + 1, s))
        else:
            idx = [index(tok)]
        for i in idx:
            if i not in out:
                out.append(i)
    return out


def parse_size(s):
    m = re.fullmatch(r"\s*(\d+)\s*[xX]\s*(\d+)\s*", s)
    if not m:
        raise UserError("--size: '%s' is not WIDTHxHEIGHT (e.g. 1200x900)" % s)
    w, h = int(m.group(1)), int(m.group(2))
    if not (200 <= w <= 8000 and 150 <= h <= 8000):
        raise UserError("--size: %dx%d is out of range (200..8000 x 150..8000)" % (w, h))
    return w, h


# ----------------------------------------------------------------------------
# Reading a frame
# ----------------------------------------------------------------------------

def dihedral_range(P, T):
    """Per-tet (min, max) dihedral angle in degrees, computed from positions."""
    import numpy as np
    X = P[T]
    normals = []
    for a, b, c, k in ((1, 2, 3, 0), (0, 2, 3, 1), (0, 1, 3, 2), (0, 1, 2, 3)):
        n = np.cross(X[:, b] - X[:, a], X[:, c] - X[:, a])
        s = np.einsum("ij,ij->i", n, X[:, k] - X[:, a])
        n = np.where((s > 0)[:, None], -n, n)  # outward: away from the opposite vertex
        ln = np.linalg.norm(n, axis=1)
        normals.append(n / np.where(ln > 0, ln, 1.0)[:, None])
    ang = []
    for i in range(4):
        for j in range(i + 1, 4):
            d = -np.einsum("ij,ij->i", normals[i], normals[j])
            ang.append(np.degrees(np.arccos(np.clip(d, -1.0, 1.0))))
    ang = np.array(ang)
    mn, mx = ang.min(axis=0), ang.max(axis=0)
    # A degenerate tet (zero-area face) counts as the worst possible.
    degenerate = np.zeros(len(T), dtype=bool)
    for n in normals:
        degenerate |= ~np.any(n != 0, axis=1)
    mn[degenerate], mx[degenerate] = 0.0, 180.0
    return mn, mx


class Frame:
    pass


def read_frame(vtk, path, need_angles=True):
    import numpy as np
    from vtkmodules.util.numpy_support import vtk_to_numpy

    if not os.path.isfile(path):
        raise UserError("%s: frame file is missing" % path)
    errors = []
    reader = vtk.vtkXMLUnstructuredGridReader()

    def on_error(obj, event, calldata=None):
        errors.append(str(calldata).strip() if calldata else "read error")
    try:
        on_error.CallDataType = vtk.VTK_STRING
    except AttributeError:
        pass
    reader.AddObserver("ErrorEvent", on_error)
    reader.SetFileName(path)
    reader.Update()
    g = reader.GetOutput()
    if errors or g is None or g.GetNumberOfPoints() == 0 or g.GetNumberOfCells() == 0:
        why = errors[0].splitlines()[-1] if errors else "not a VTK XML unstructured grid, truncated, or empty"
        raise UserError("%s: cannot read this VTU file (%s)" % (path, why))
    f = Frame()
    f.grid = g
    f.P = vtk_to_numpy(g.GetPoints().GetData()).astype(float)
    f.bounds = g.GetBounds()
    if not np.all(np.isfinite(f.P)):
        raise UserError("%s: non-finite point coordinates" % path)
    if not need_angles:
        return f
    types = vtk_to_numpy(g.GetCellTypesArray())
    if not np.all(types == vtk.VTK_TETRA):
        raise UserError("%s: only tetrahedral meshes are supported (found cell types %s)"
                        % (path, sorted(set(int(t) for t in types))))
    conn = vtk_to_numpy(g.GetCells().GetConnectivityArray())
    f.T = conn.reshape(-1, 4).astype(np.int64)
    cd = g.GetCellData()
    mn = mx = None
    for lo, hi in (("min_dihedral_deg", "max_dihedral_deg"), ("min_dihedral", "max_dihedral")):
        a, b = cd.GetArray(lo), cd.GetArray(hi)
        if a is not None and b is not None and a.GetNumberOfTuples() == len(f.T):
            mn, mx = vtk_to_numpy(a).astype(float), vtk_to_numpy(b).astype(float)
            f.angle_source = "cell arrays %s/%s" % (lo, hi)
            break
    if mn is None:
        mn, mx = dihedral_range(f.P, f.T)
        f.angle_source = "computed"
    f.min_dih, f.max_dih = mn, mx
    cls = np.full(len(f.T), len(CLASSES), dtype=np.int64)
    for i in reversed(range(len(CLASSES))):
        _, _, lo, hi = CLASSES[i]
        cls[(mn < lo) | (mx > hi)] = i
    f.cls = cls
    return f


# ----------------------------------------------------------------------------
# X server
# ----------------------------------------------------------------------------

class Display:
    """Makes sure VTK has an X server: starts a private Xvfb when needed."""

    def __init__(self, vtk, w, h):
        self.proc = None
        probe = vtk.vtkRenderWindow()
        needs_x = probe.GetClassName() == "vtkXOpenGLRenderWindow"
        del probe
        if not needs_x or os.environ.get("DISPLAY"):
            return
        xvfb = None
        for d in os.environ.get("PATH", "/usr/bin:/bin").split(os.pathsep) + ["/usr/bin"]:
            if os.access(os.path.join(d, "Xvfb"), os.X_OK):
                xvfb = os.path.join(d, "Xvfb")
                break
        if xvfb is None:
            raise RuntimeFailure("Debian's VTK renders through X, $DISPLAY is not set and Xvfb is not "
                                 "installed (apt-get install xvfb, or run tools/install-deps.sh)")
        r, wfd = os.pipe()
        screen = "%dx%dx24" % (max(1280, w + 64), max(1024, h + 64))
        try:
            self.proc = subprocess.Popen([xvfb, "-displayfd", str(wfd), "-screen", "0", screen,
                                          "-nolisten", "tcp"], pass_fds=(wfd,),
                                         stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                                         stderr=subprocess.DEVNULL)
        finally:
            os.close(wfd)
        buf = b""
        try:
            while not buf.endswith(b"\n"):
                ready, _, _ = select.select([r], [], [], 20.0)
                if not ready:
                    break
                chunk = os.read(r, 64)
                if not chunk:
                    break
                buf += chunk
        finally:
            os.close(r)
        num = buf.decode(errors="replace").strip()
        if not num.isdigit():
            self.close()
            raise RuntimeFailure("could not start Xvfb (%s)" % xvfb)
        os.environ["DISPLAY"] = ":" + num

    def close(self):
        if self.proc is not None:
            self.proc.terminate()
            try:
                self.proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
            self.proc = None


# ----------------------------------------------------------------------------
# Rendering
# ----------------------------------------------------------------------------

CAMERAS = {
    # direction from the focal point to the eye, z up
    "iso": (1.0, -1.35, 0.85),
    "front": (0.0, -1.0, 0.0),
    "side": (1.0, 0.0, 0.0),
}

# Fraction of the picture the body may occupy, leaving room for the text at
# the top left and the legend at the top right.
BODY_BOX = (0.03, 0.97, 0.04, 0.76)  # x0, x1, y0, y1 (y up)


def camera_frame(view):
    import numpy as np
    d = np.array(CAMERAS[view], dtype=float)
    d /= np.linalg.norm(d)
    up = np.array([0.0, 0.0, 1.0])
    right = np.cross(-d, up)
    right /= np.linalg.norm(right)
    up = np.cross(right, -d)
    return d, right, up


def projected_extent(P, view):
    """(min right, max right, min up, max up, min depth, max depth) of points P."""
    d, right, up = camera_frame(view)
    pr, pu, pd = P @ right, P @ up, P @ d
    return [pr.min(), pr.max(), pu.min(), pu.max(), pd.min(), pd.max()]


def fit_camera(extent, view, w, h):
    """Parallel camera so that the projected extent fills BODY_BOX of a w x h picture."""
    d, right, up = camera_frame(view)
    r0, r1, u0, u1, d0, d1 = extent
    bw, bh = max(r1 - r0, 1e-12), max(u1 - u0, 1e-12)
    aspect = w / h
    fx, fy = BODY_BOX[1] - BODY_BOX[0], BODY_BOX[3] - BODY_BOX[2]
    scale = max(bh / (2 * fy), bw / (2 * fx * aspect))  # half the visible height
    # Put the centre of the body's projection at the centre of BODY_BOX.
    sx = (BODY_BOX[0] + BODY_BOX[1]) - 1.0  # normalised [-1, 1] picture coordinates
    sy = (BODY_BOX[2] + BODY_BOX[3]) - 1.0
    cr, cu, cd = 0.5 * (r0 + r1), 0.5 * (u0 + u1), 0.5 * (d0 + d1)
    focal = (cr - sx * scale * aspect) * right + (cu - sy * scale) * up + cd * d
    size = max(bw, bh, d1 - d0, 1e-9)
    dist = 4.0 * size
    return {"focal": focal, "position": focal + dist * d, "up": up, "scale": scale,
            "clip": (dist - 0.5 * (d1 - d0) - size, dist + 0.5 * (d1 - d0) + size)}


class Renderer:
    def __init__(self, vtk, w, h, cam, shown):
        self.vtk = vtk
        self.shown = shown
        self.w, self.h = w, h
        # 2x supersampling unless the framebuffer would get huge
        self.ss = SUPERSAMPLE if max(w, h) * SUPERSAMPLE <= 8192 else 1
        ren = vtk.vtkRenderer()
        ren.SetBackground(*BACKGROUND)
        ren.SetUseDepthPeeling(1)
        ren.SetMaximumNumberOfPeels(6)
        ren.SetOcclusionRatio(0.0)
        win = vtk.vtkRenderWindow()
        win.SetOffScreenRendering(1)
        win.SetAlphaBitPlanes(1)
        win.SetMultiSamples(0)
        win.AddRenderer(ren)
        win.SetSize(w * self.ss, h * self.ss)
        c = ren.GetActiveCamera()
        c.ParallelProjectionOn()
        c.SetFocalPoint(*cam["focal"])
        c.SetPosition(*cam["position"])
        c.SetViewUp(*cam["up"])
        c.SetParallelScale(cam["scale"])
        c.SetClippingRange(*cam["clip"])
        # A headlight plus a weaker fill light from the upper left: flat-shaded
        # faces stay distinguishable without turning the class colours muddy.
        ren.AutomaticLightCreationOff()
        head = vtk.vtkLight()
        head.SetLightTypeToHeadlight()
        head.SetIntensity(0.75)
        ren.AddLight(head)
        fill = vtk.vtkLight()
        fill.SetLightTypeToCameraLight()
        fill.SetPosition(-1.0, 1.0, 1.0)
        fill.SetFocalPoint(0.0, 0.0, 0.0)
        fill.SetIntensity(0.35)
        ren.AddLight(fill)
        self.ren, self.win, self.cam = ren, win, cam
        self.actors = []

    def clear(self):
        for a in self.actors:
            self.ren.RemoveActor(a)
        self.actors = []

    def add(self, actor):
        self.ren.AddActor(actor)
        self.actors.append(actor)

    def tet_actor(self, P, T, colour):
        import numpy as np
        vtk = self.vtk
        from vtkmodules.util.numpy_support import numpy_to_vtk, numpy_to_vtkIdTypeArray
        X = P[T].reshape(-1, 3)  # 4 vertices per tet
        base = (np.arange(len(T)) * 4)[:, None]
        tri = np.array([[1, 2, 3], [0, 3, 2], [0, 1, 3], [0, 2, 1]])
        tris = (base[:, None, :] + tri[None, :, :]).reshape(-1, 3)
        cells = np.hstack([np.full((len(tris), 1), 3), tris]).astype(np.int64).ravel()
        pts = vtk.vtkPoints()
        pts.SetData(numpy_to_vtk(np.ascontiguousarray(X), deep=1))
        ca = vtk.vtkCellArray()
        ca.SetCells(len(tris), numpy_to_vtkIdTypeArray(cells, deep=1))
        pd = vtk.vtkPolyData()
        pd.SetPoints(pts)
        pd.SetPolys(ca)
        m = vtk.vtkPolyDataMapper()
        m.SetInputData(pd)
        m.ScalarVisibilityOff()
        actor = vtk.vtkActor()
        actor.SetMapper(m)
        p = actor.GetProperty()
        p.SetColor(*colour)
        p.SetInterpolationToFlat()
        p.SetAmbient(0.50)
        p.SetDiffuse(0.58)
        p.SetSpecular(0.05)
        p.EdgeVisibilityOn()
        p.SetEdgeColor(0.15, 0.15, 0.15)
        p.SetLineWidth(0.8 * self.ss)
        return actor

    def render(self, frame):
        import numpy as np
        vtk = self.vtk
        from vtkmodules.util.numpy_support import vtk_to_numpy
        self.clear()

        # The skin: the boundary of the body, light translucent grey.
        surf = vtk.vtkDataSetSurfaceFilter()
        surf.SetInputData(frame.grid)
        norms = vtk.vtkPolyDataNormals()
        norms.SetInputConnection(surf.GetOutputPort())
        norms.SetFeatureAngle(50.0)
        norms.SplittingOn()
        norms.ConsistencyOn()
        norms.AutoOrientNormalsOff()
        m = vtk.vtkPolyDataMapper()
        m.SetInputConnection(norms.GetOutputPort())
        m.ScalarVisibilityOff()
        skin = vtk.vtkActor()
        skin.SetMapper(m)
        p = skin.GetProperty()
        p.SetColor(*SKIN_COLOUR)
        p.SetOpacity(0.22)
        p.SetAmbient(0.25)
        p.SetDiffuse(0.75)
        p.SetSpecular(0.15)
        p.SetSpecularPower(20)
        self.add(skin)

        # Silhouette-ish outline: the skin's triangle edges, very faint.
        em = vtk.vtkPolyDataMapper()
        ext = vtk.vtkExtractEdges()
        ext.SetInputConnection(surf.GetOutputPort())
        em.SetInputConnection(ext.GetOutputPort())
        em.ScalarVisibilityOff()
        edges = vtk.vtkActor()
        edges.SetMapper(em)
        ep = edges.GetProperty()
        ep.SetColor(0.45, 0.45, 0.50)
        ep.SetOpacity(0.18)
        ep.SetLineWidth(1.0 * self.ss)
        ep.LightingOff()
        self.add(edges)

        # The bad tets, opaque, one actor per class, each tet
        # drawn as its 4 faces with its own vertices so flat shading stays crisp.
        for k, (_, colour, _, _) in enumerate(CLASSES):
            sel = np.nonzero(frame.cls == k)[0]
            if len(sel) and k in self.shown:
                self.add(self.tet_actor(frame.P, frame.T[sel], colour))

        self.win.Render()

        grab = vtk.vtkWindowToImageFilter()
        grab.SetInput(self.win)
        grab.ShouldRerenderOff()  # just rendered
        grab.SetInputBufferTypeToRGB()
        grab.ReadFrontBufferOff()
        grab.Update()
        img = grab.GetOutput()
        wi, hi, _ = img.GetDimensions()
        a = vtk_to_numpy(img.GetPointData().GetScalars()).reshape(hi, wi, -1)[:, :, :3]
        a = a[::-1].astype(np.float32)  # VTK images start at the bottom row
        s = self.ss
        a = a[: self.h * s, : self.w * s].reshape(self.h, s, self.w, s, 3).mean(axis=(1, 3))
        return np.clip(a / 255.0, 0.0, 1.0)

    def close(self):
        self.clear()
        self.win.Finalize()
        del self.win
        del self.ren


# ----------------------------------------------------------------------------
# Composition: picture, text and legend (matplotlib, Agg)
# ----------------------------------------------------------------------------

def fmt_angle(a):
    """2 decimals, but enough digits to tell a near-degenerate tet from 0 or 180."""
    if 0.0 < a < 0.1:
        return "%.2g" % a
    if 179.9 < a < 180.0:
        return "%.3f" % a
    return "%.2f" % a


def compose(img, frame, info, args, out_path, w, h):
    import numpy as np
    import matplotlib
    matplotlib.use("Agg")
    from matplotlib.figure import Figure
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.patches import Patch

    dpi = 100.0
    fig = Figure(figsize=(w / dpi, h / dpi), dpi=dpi)
    FigureCanvasAgg(fig)
    ax = fig.add_axes([0, 0, 1, 1])
    ax.imshow(img, interpolation="nearest", extent=(0, w, 0, h), aspect="auto")
    ax.set_xlim(0, w)
    ax.set_ylim(0, h)
    ax.axis("off")
    fs = max(7.0, min(w, h * 4 / 3) / 1200.0 * 14.0)  # font size scales with the picture

    counts = np.bincount(frame.cls, minlength=len(CLASSES) + 1)
    lines = []
    title = args.title if args.title is not None else info["run"]
    when = []
    if info["step"] is not None:
        when.append("step %d" % info["step"])
    if info["time"] is not None:
        when.append("t = %.4g s" % info["time"])
    if info["count"] > 1:
        when.append("frame %d/%d" % (info["index"], info["count"] - 1))
    mn, mx = float(frame.min_dih.min()), float(frame.max_dih.max())
    lines.append("    ".join(when))
    lines.append("dihedral angles %s\u00b0 \u2013 %s\u00b0    %d tets, %d drawn"
                 % (fmt_angle(mn), fmt_angle(mx), len(frame.T), int(sum(counts[k] for k in args.shown))))
    y = h - 0.030 * h
    if title:
        ax.text(0.025 * w, y, title, fontsize=fs * 1.35, fontweight="bold", va="top", ha="left",
                color="#111111")
        y -= fs * 1.35 * 1.9
    ax.text(0.025 * w, y, "\n".join(lines), fontsize=fs, va="top", ha="left", color="#222222",
            linespacing=1.5)

    handles = []
    for k, ((name, col, lo, hi), n) in enumerate(zip(CLASSES, counts)):
        label = "< %g\u00b0 or > %g\u00b0   (%d)" % (lo, hi, n)
        if k in args.shown:
            handles.append(Patch(facecolor=col, edgecolor="#333333", linewidth=0.6, label=label))
        else:
            handles.append(Patch(facecolor="white", edgecolor=col, linewidth=1.2, hatch="////",
                                 label=label + ", not drawn"))
    handles.append(Patch(facecolor=SKIN_COLOUR + (0.35,), edgecolor="#999999", linewidth=0.6,
                         label="boundary (better tets not drawn)"))
    leg = ax.legend(handles=handles, loc="upper right", bbox_to_anchor=(0.985, 0.975),
                    fontsize=fs * 0.9, title="worst dihedral angle   (tets)",
                    title_fontsize=fs * 0.9, frameon=True, framealpha=0.9, edgecolor="#bbbbbb",
                    handlelength=1.6, handleheight=1.1, borderpad=0.7, labelspacing=0.45)
    leg.get_frame().set_linewidth(0.6)
    leg._legend_box.align = "left"
    fig.savefig(out_path, dpi=dpi, facecolor="white")


# ----------------------------------------------------------------------------

def main(argv):
    ap = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n\n")[0].strip(),
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog="Exit codes: 0 ok, 1 runtime failure, 2 bad input.")
    ap.add_argument("input", metavar="INPUT", help=".pvd, directory containing one, or .vtu")
    ap.add_argument("-o", "--outdir", metavar="OUTDIR", default=None,
                    help="where to write frame_NNNN.png (default: INPUT's directory/pictures)")
    ap.add_argument("--frames", default="all",
                    help="all, or a comma list of indices, first, last and start:stop[:step] ranges "
                         "(e.g. 0,45,90 or 0:last:10; default all)")
    ap.add_argument("--size", default="1200x900", help="picture size WIDTHxHEIGHT (default 1200x900)")
    ap.add_argument("--camera", default="iso", choices=sorted(CAMERAS), help="view direction (default iso)")
    ap.add_argument("--title", default=None, help="title text (default: the run's name; '' for none)")
    ap.add_argument("--classes", default="red,orange,yellow,green",
                    help="which classes to draw, e.g. red,orange to see only the worst tets "
                         "(default: all four)")
    ap.add_argument("-q", "--quiet", action="store_true", help="do not list the files written")
    args = ap.parse_args(argv)

    w, h = parse_size(args.size)
    names = [c[0] for c in CLASSES]
    shown = set()
    for tok in args.classes.split(","):
        tok = tok.strip().lower()
        if tok not in names:
            raise UserError("--classes: '%s' is not one of %s" % (tok, ",".join(names)))
        shown.add(names.index(tok))
    args.shown = shown
    frames, run = resolve_input(args.input)
    chosen = parse_frames(args.frames, len(frames))
    if not chosen:
        raise UserError("--frames: no frames selected")

    outdir = args.outdir
    if outdir is None:
        base = args.input if os.path.isdir(args.input) else os.path.dirname(os.path.abspath(args.input))
        outdir = os.path.join(base, "pictures")

    try:
        import numpy  # noqa: F401
    except ImportError:
        raise RuntimeFailure("python3-numpy is not installed (run tools/install-deps.sh)")
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        raise RuntimeFailure("python3-matplotlib is not installed (run tools/install-deps.sh)")
    try:
        import vtkmodules.all as vtk
        import vtkmodules.util.numpy_support  # noqa: F401
    except ImportError:
        raise RuntimeFailure("python3-vtk9 is not installed (run tools/install-deps.sh)")
    vtk.vtkObject.GlobalWarningDisplayOff()

    # Pass 1: read every chosen frame once for its bounds (and to validate all of
    # them before anything is written).
    extent = None
    for i in chosen:
        f = read_frame(vtk, frames[i]["file"], need_angles=False)
        e = projected_extent(f.P, args.camera)
        extent = e if extent is None else [min(extent[k], e[k]) if k % 2 == 0 else max(extent[k], e[k])
                                           for k in range(6)]
        del f
    cam = fit_camera(extent, args.camera, w, h)

    try:
        os.makedirs(outdir, exist_ok=True)
    except OSError as e:
        raise RuntimeFailure("%s: cannot create the output directory (%s)" % (outdir, e.strerror))
    if not os.access(outdir, os.W_OK):
        raise RuntimeFailure("%s: output directory is not writable" % outdir)

    display = Display(vtk, w, h)
    renderer = None
    try:
        renderer = Renderer(vtk, w, h, cam, shown)
        for i in chosen:
            fr = frames[i]
            frame = read_frame(vtk, fr["file"])
            img = renderer.render(frame)
            info = {"run": run, "step": fr["step"], "time": fr["time"], "index": i, "count": len(frames)}
            out = os.path.join(outdir, "frame_%04d.png" % i)
            try:
                compose(img, frame, info, args, out, w, h)
            except OSError as e:
                raise RuntimeFailure("%s: cannot write (%s)" % (out, e.strerror or e))
            if not args.quiet:
                n_bad = int(sum((frame.cls == k).sum() for k in args.shown))
                print("%s  (frame %d, %d of %d tets drawn, dihedral %.2f-%.2f deg)"
                      % (out, i, n_bad, len(frame.T), frame.min_dih.min(), frame.max_dih.max()))
    finally:
        if renderer is not None:
            renderer.close()
        display.close()
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1:]))
    except UserError as e:
        print("%s: error: %s" % (PROG, e), file=sys.stderr)
        sys.exit(2)
    except RuntimeFailure as e:
        print("%s: error: %s" % (PROG, e), file=sys.stderr)
        sys.exit(1)
    except KeyboardInterrupt:
        sys.exit(130)
