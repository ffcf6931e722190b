"""The VTK peer: renders a tetrahedral mesh with VTK's unstructured-grid volume mappers in the scene
of the authors' EVF-Ray code (``configs/scenes/peer-vfray.yaml``, ``../shared/docs/PEER_SCENES.md``)
and times each frame.

Run as ``python -m analysis.peers.vtk_runner --mesh MESH.vtk --mapper MAPPER --size N ...``. VTK
comes from ``requirements-peers.txt`` (``make peers``); this module imports it only inside
``main`` so that the rest of the package and its tests load without it.

Mappers:

- ``bunyk-preint``: ``vtkUnstructuredGridVolumeRayCastMapper`` (Bunyk's traversal) with
  ``vtkUnstructuredGridPreIntegration`` (VTK's default integrator for point scalars).
- ``bunyk-linear``: the same mapper with ``vtkUnstructuredGridLinearRayIntegrator``, the exact
  integral for colours and extinctions linear between transfer-function nodes.
- ``zsweep``: ``vtkUnstructuredGridVolumeZSweepMapper`` with its default integrator (the same
  pre-integration table).

The scene. The runner normalises the mesh itself as the authors' code does (bounding box centred at
the origin, divided by its largest half-extent; scalar s' = (s - min) / (max - min)) and computes
L_max, the longest tet edge after normalisation. The camera is orthographic along +z with view-up
(0, -1, 0). VTK casts the ray of image column x through normalised device coordinate 2x/N - 1
(no half-pixel offset; rows alike), so a parallel scale of N/(N-1) with the focal point moved by
1/(N-1) towards +x and towards -y puts column i on x = 2i/(N-1) - 1 and, once VTK's bottom-up rows
are flipped, output row j on y = 2j/(N-1) - 1 (row 0 at y = -1). Colour: four flat bands of the
256-entry table, each edge a ramp of width ``BAND_EDGE_WIDTH`` in s'. VTK turns a scalar opacity
value o with unit distance d into an extinction coefficient o / d per world unit, so opacity 0.2
with unit distance L_max is tau = 0.2 / L_max, the scene's 0.2 per L_max.

The image. VTK's mappers convert each ray's float RGBA to 8 bits (truncation) and draw that image
as a texture with linear filtering across the viewport, whose texel mapping blends neighbouring
rays by up to half a pixel towards the image borders; the window is therefore not the ray image.
For the Bunyk mappers the runner re-casts every ray after the timed frames with the mapper's own
ray iterator and integrator (VTK's per-pixel loop, including its stop at opacity 0.99, written
here with VTK's objects) to get the float values before VTK's clamp, NaN included; it checks them
against the window (``window_check_max_levels``: the re-cast rays in 8 bits, filtered as VTK
displays them, against the window's pixels, about one level of filter rounding at most). That
costs about one more frame, in Python; ``--image-source window`` skips it. For ZSweep, whose
internals are not exposed, the image is always the window read back (8 bits, filtered).

Threads: ``--threads`` sets the Bunyk mapper's NumberOfThreads, the threads of its own
vtkMultiThreader, which take the image rows in turn; VTK's per-frame set-up before them (the
view-dependent face data and per-pixel entry lists) runs on one thread. ZSweep has no threads.

Off-screen rendering needs no X server: unless VTK_DEFAULT_OPENGL_WINDOW says otherwise the runner
asks VTK's wheel for ``vtkEGLRenderWindow`` (EGL with Mesa's software llvmpipe, the Debian packages
of ``scripts/debian-packages-peers.txt``), then ``vtkOSOpenGLRenderWindow`` (OSMesa). The
mappers compute the image on the CPU; OpenGL only draws it, kept in the calling thread
(LP_NUM_THREADS=0 unless set) so that the process's CPU time is the mapper's.

Timing: each frame is one ``vtkRenderWindow.Render()``, timed by wall clock and by the process's
CPU time. The first frame also builds VTK's structures (Bunyk's face lists, the pre-integration
table), so it is reported apart; the medians are over the others.

Exit codes: 0 done; 2 bad arguments; 3 bad mesh (the message names the file); 4 VTK not installed;
5 no off-screen OpenGL window could be made.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import resource
import statistics
import struct
import sys
import time
import zlib
from pathlib import Path
from typing import Any

from analysis.atomic import atomic_path

MAPPERS = ("bunyk-preint", "bunyk-linear", "zsweep")

EXIT_BAD_MESH = 3
EXIT_NO_VTK = 4
EXIT_NO_WINDOW = 5

NO_VTK_MESSAGE = "vtk is not installed: run `make peers` (pip install -r requirements-peers.txt)"

# The scene's transfer function: 256 entries indexed floor(255 s'), four flat bands of 64 entries.
TABLE_ENTRIES = 256
BAND_COLOURS = ((1.0, 0.0, 0.0), (1.0, 1.0, 0.0), (0.0, 1.0, 1.0), (0.0, 0.0, 1.0))
EXTINCTION = 0.2  # per L_max
# VTK's colour functions are piecewise linear: a band edge is a ramp from the lower band's colour
# at edge - BAND_EDGE_WIDTH to the upper band's at the edge (entry 64 starts at s' = 64/255). Not
# narrower: VTK's linear integrator splits each segment at the ramp's ends and computes the Psi of
# every piece in float as (1 - exp(-tau d)) / (tau d), which loses all its digits when the piece's
# optical depth tau d nears 1e-7, and the colour of a piece whose two ends differ is then off by
# up to |C_front - C_back|. On blunt at 512 against tetcast's peer-vfray image, pixels within
# 2/255: 86.2% at 1e-6, 95.9% at 1e-5, 98.1% at 1e-4, 98.2% at 3e-4, 97.9% at 1e-3, 95.9% at 4e-3
# (the ramp itself then shows).
BAND_EDGE_WIDTH = 3e-4

# Offscreen OpenGL windows to try, in order, when VTK_DEFAULT_OPENGL_WINDOW is not set: EGL with
# Mesa's software renderer needs no X server and no GPU; OSMesa needs libOSMesa.
WINDOW_CANDIDATES = ("vtkEGLRenderWindow", "vtkOSOpenGLRenderWindow")

CAMERA_DISTANCE = 10.0  # the eye's distance from the z = 0 plane; orthographic, so only clipping


class BadMesh(Exception):
    """The mesh file cannot be rendered; the message names the file."""


# ---------------------------------------------------------------------------------------------
# Pure helpers (no VTK)


def band_edges() -> list[float]:
    """The s' values where a band starts: entry 64k of the table begins at s' = 64k/255."""
    per_band = TABLE_ENTRIES // len(BAND_COLOURS)
    return [per_band * k / (TABLE_ENTRIES - 1) for k in range(1, len(BAND_COLOURS))]


def colour_nodes(width: float | None = None) -> list[tuple[float, tuple[float, float, float]]]:
    """The (s', rgb) nodes of the piecewise-linear colour function that stands for the bands."""
    nodes = [(0.0, BAND_COLOURS[0])]
    for k, edge in enumerate(band_edges()):
        nodes.append((edge - (BAND_EDGE_WIDTH if width is None else width), BAND_COLOURS[k]))
        nodes.append((edge, BAND_COLOURS[k + 1]))
    nodes.append((1.0, BAND_COLOURS[-1]))
    return nodes


def camera_setup(size: int) -> dict[str, Any]:
    """Orthographic camera that puts VTK's ray of column i on x = 2i/(N-1) - 1 and of (flipped) row
    j on y = 2j/(N-1) - 1. VTK's ray of image column x is at device coordinate 2x/N - 1, so the
    half-height h must satisfy h * 2/N = 2/(N-1) and the centre sits 1/(N-1) beyond the middle."""
    if size < 2:
        raise ValueError("the image must be at least 2 x 2")
    half = size / (size - 1)
    shift = 1.0 / (size - 1)
    # Screen right is world +x; screen up is world -y (view-up (0, -1, 0)).
    centre = (shift, -shift)
    return {
        "parallel_scale": half,
        "focal_point": (centre[0], centre[1], 0.0),
        "position": (centre[0], centre[1], -CAMERA_DISTANCE),
        "view_up": (0.0, -1.0, 0.0),
        "clipping_range": (CAMERA_DISTANCE - 2.0, CAMERA_DISTANCE + 2.0),
    }


def normalise(points, scalars):
    """The authors' normalisation: the vertex bounding box centred at the origin and divided by its
    largest half-extent; the scalar mapped to [0, 1] (a constant scalar maps to 0)."""
    import numpy as np

    lo = points.min(axis=0)
    hi = points.max(axis=0)
    half = float((hi - lo).max()) / 2.0
    if not half > 0.0:
        raise ValueError("the mesh has no extent")
    centred = (points - (lo + hi) / 2.0) / half
    smin = float(scalars.min())
    smax = float(scalars.max())
    if smax > smin:
        s = (scalars - smin) / (smax - smin)
    else:
        s = np.zeros_like(scalars)
    return centred, s, (smin, smax)


def longest_edge(points, tets) -> float:
    """The longest of the six edges of every tet."""
    import numpy as np

    longest = 0.0
    for a, b in ((0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)):
        d = points[tets[:, a]] - points[tets[:, b]]
        longest = max(longest, float(np.sqrt((d * d).sum(axis=1)).max()))
    return longest


def medians(frames: list[dict[str, float]]) -> tuple[float, float]:
    """Median wall and CPU seconds over frames 2..K, or the first frame when K == 1."""
    steady = frames[1:] or frames[:1]
    return (
        statistics.median(f["wall_s"] for f in steady),
        statistics.median(f["cpu_s"] for f in steady),
    )


def to_8bit(rgb):
    """VTK's own conversion of a channel to 8 bits: truncation of 255 c, clamped to [0, 255] (NaN
    counts as 0)."""
    import numpy as np

    v = np.nan_to_num(np.asarray(rgb, dtype=np.float64) * 255.0, nan=0.0, posinf=255.0, neginf=0.0)
    return np.clip(np.floor(v), 0, 255).astype(np.uint8)


def png_bytes(rgb8) -> bytes:
    """An 8-bit RGB PNG of an (H, W, 3) uint8 array, row 0 first."""
    import numpy as np

    rgb8 = np.ascontiguousarray(rgb8, dtype=np.uint8)
    h, w, _ = rgb8.shape
    raw = b"".join(b"\x00" + rgb8[r].tobytes() for r in range(h))

    def chunk(kind: bytes, data: bytes) -> bytes:
        crc = zlib.crc32(kind + data)
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", crc)

    header = struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)
    body = chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(raw, 6)) + chunk(b"IEND", b"")
    return b"\x89PNG\r\n\x1a\n" + body


def differences(mapper: str, image_source: str, edge_width: float = BAND_EDGE_WIDTH) -> list[str]:
    """Every remaining difference between what VTK renders here and tetcast's peer-vfray scene."""
    zsweep = mapper == "zsweep"
    out = [
        "Colour bands: VTK's colour transfer function is piecewise linear, so each band edge is a "
        f"ramp of width {edge_width:g} in s' ending at 64k/255 rather than a jump between "
        "two entries of a 256-entry table read at floor(255 s').",
        "Pixel positions: VTK puts column x of its image (a Bunyk ray, a ZSweep pixel) at "
        "device coordinate 2x/N - 1; the parallel scale N/(N-1) and the focal point moved by "
        "1/(N-1) put them on x, y = 2i/(N-1) - 1 as in tetcast, up to the float rounding of "
        "VTK's projection.",
        "Compositing: VTK composites front to back (acc += (1 - acc_alpha) segment), "
        "algebraically the same as the scene's back-to-front over operator; the sums differ by "
        "float rounding.",
        "8-bit conversion: VTK truncates 255 c clamped to [0, 255] in the mapper, as the scene "
        "does; a NaN channel becomes 0 there and a ray with NaN opacity is left empty.",
        "Scalars and coordinates: the runner normalises them in double precision before VTK "
        "sees them; tetcast's scene computes in float.",
    ]
    if zsweep:
        out += [
            "Early termination: none, as in the scene.",
            "Image: VTK's ZSweep keeps its float image to itself, so the image here is the window "
            "read back: VTK's 8-bit ray image drawn as a linearly filtered texture whose texel "
            "mapping blends neighbouring rays by up to half a pixel towards the borders.",
            "Geometry: ZSweep truncates every projected vertex to a whole pixel of its image "
            "before it scan-converts the faces, so the mesh moves by up to one pixel, and the "
            "depths it interpolates across a face follow the moved vertices; "
            "on a homogeneous slab of six tets its opacity was up to 91% too low over half the "
            "tets.",
            "Threads: ZSweep is single-threaded.",
        ]
    else:
        out += [
            "Early termination: VTK's Bunyk mapper stops a ray once its opacity reaches 0.99 at "
            "the end of a batch of intersections (hard-coded, no switch); the scene has none.",
            "Image: " + (
                "the float image here re-casts the mapper's rays with its own iterator and "
                "integrator after the timed frames, before VTK's 8-bit clamp; "
                "window_check_max_levels is how far the window VTK drew is from those rays "
                "converted and filtered as VTK displays them."
                if image_source == "rays"
                else "the window read back: VTK's 8-bit ray image drawn as a linearly filtered "
                "texture whose texel mapping blends neighbouring rays by up to half a pixel "
                "towards the borders."
            ),
            "Degenerate faces: VTK's Bunyk traversal returns NaN scalars or lengths for rays "
            "lying in a face seen edge-on (nan_rays counts them), such as rays along a planar "
            "side of the mesh at x = -1 or +1.",
        ]
    if mapper in ("bunyk-preint", "zsweep"):
        out += [
            "Integration: vtkUnstructuredGridPreIntegration reads a 128 x 128 x 256 table (front "
            "scalar, back scalar, length) at its nearest entry; lengths are scaled to the longest "
            "cell bounding-box diagonal and scalars to 127 steps, so band edges move to the "
            "nearest of those steps (up to 1/254 in s'); the scene reads a 512 x 512 Psi table "
            "with the exact colours at the segment's ends.",
            "Pre-integration table: VTK fills its length axis incrementally (a longer segment "
            "composited from shorter ones, computed by its partial pre-integration integrator), "
            "which approximates the integral: a homogeneous slab's opacity came out up to 4% "
            "off.",
            "NaN: the table lookup clamps its indices, so a NaN scalar or length gives a finite "
            "colour, not NaN.",
        ]
    if mapper == "bunyk-linear":
        out += [
            "Integration: VTK's linear ray integrator computes Psi from a closed form (Dawson's "
            "integral, in float) instead of reading a 512 x 512 table, and splits every segment "
            "at each transfer-function node it crosses, so a band edge inside a tet changes the "
            "colour there; the scene interpolates between the colours at the segment's two "
            "ends.",
            "Float Psi: for a piece of optical depth near 1e-7 VTK's float Psi has no correct "
            "digits, so a ramp piece can add an error up to the colour step (negative channels "
            "occur); the band-edge ramp width keeps the pieces long enough for most rays.",
        ]
    return out


def current_rss_bytes() -> int | None:
    """The process's resident memory now (Linux), to tell the mesh's share of the peak from the
    renderer's."""
    try:
        with open("/proc/self/statm") as f:
            return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")
    except (OSError, ValueError, IndexError):
        return None


def write_atomic_bytes(path: str, data: bytes) -> None:
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())


def write_npy(path: str, array) -> None:
    import numpy as np

    with atomic_path(path) as tmp:
        with open(tmp, "wb") as f:
            np.save(f, array)
            f.flush()
            os.fsync(f.fileno())


# ---------------------------------------------------------------------------------------------
# VTK


def import_vtk():
    """The VTK classes the runner uses, as one namespace. Only the modules it needs are loaded
    (``vtkmodules.all`` takes seconds more); the two OpenGL modules register the classes that
    stand in for the abstract render window and ray-cast image display at run time."""
    import types

    from vtkmodules import (
        vtkCommonCore,
        vtkCommonDataModel,
        vtkIOLegacy,
        vtkRenderingCore,
        vtkRenderingOpenGL2,  # noqa: F401
        vtkRenderingVolume,
        vtkRenderingVolumeOpenGL2,  # noqa: F401
    )

    namespace = types.SimpleNamespace()
    modules = (vtkCommonCore, vtkCommonDataModel, vtkIOLegacy, vtkRenderingCore, vtkRenderingVolume)
    for module in modules:
        for name in dir(module):
            if name.startswith(("vtk", "VTK_")):
                setattr(namespace, name, getattr(module, name))
    return namespace


def open_window(vtk, size: int):
    """An off-screen render window of a class that can render here: VTK_DEFAULT_OPENGL_WINDOW when
    set, otherwise the first of WINDOW_CANDIDATES that supports OpenGL."""
    wanted = os.environ.get("VTK_DEFAULT_OPENGL_WINDOW")
    candidates = (wanted,) if wanted else WINDOW_CANDIDATES
    tried = []
    for name in candidates:
        os.environ["VTK_DEFAULT_OPENGL_WINDOW"] = name
        window = vtk.vtkRenderWindow()
        window.SetOffScreenRendering(1)
        window.SetSize(size, size)
        window.SetMultiSamples(0)
        window.SetAlphaBitPlanes(1)
        got = window.GetClassName()
        if got == name and window.SupportsOpenGL():
            return window
        tried.append(f"{name} (got {got})")
        window.Finalize()
    if not wanted:
        del os.environ["VTK_DEFAULT_OPENGL_WINDOW"]
    raise RuntimeError("no off-screen OpenGL window works here; tried " + ", ".join(tried))


def load_mesh(vtk, path: str):
    """Reads a legacy VTK unstructured grid of tetrahedra with one point scalar array; returns the
    normalised grid, its numpy points and tets, and the raw scalar range."""
    import numpy as np
    from vtkmodules.util import numpy_support as ns

    if not Path(path).is_file():
        raise BadMesh(f"{path}: no such file")
    reader = vtk.vtkUnstructuredGridReader()
    reader.SetFileName(path)
    if not reader.IsFileUnstructuredGrid():
        raise BadMesh(f"{path}: not a legacy VTK unstructured grid")
    reader.ReadAllScalarsOn()
    reader.Update()
    grid = reader.GetOutput()
    if grid is None or grid.GetNumberOfPoints() == 0:
        raise BadMesh(f"{path}: no points")
    ncells = grid.GetNumberOfCells()
    if ncells == 0:
        raise BadMesh(f"{path}: no tetrahedra")
    # GetCellTypes returns the per-cell array from VTK 9.6 on; GetCellTypesArray before.
    version = (vtk.vtkVersion.GetVTKMajorVersion(), vtk.vtkVersion.GetVTKMinorVersion())
    types_array = grid.GetCellTypes() if version >= (9, 6) else grid.GetCellTypesArray()
    types = ns.vtk_to_numpy(types_array)
    if not np.all(types == vtk.VTK_TETRA):
        bad = int(np.count_nonzero(types != vtk.VTK_TETRA))
        raise BadMesh(f"{path}: {bad} of {ncells} cells are not tetrahedra")
    pd = grid.GetPointData()
    scalars = pd.GetScalars()
    if scalars is None:
        one = [pd.GetArray(i) for i in range(pd.GetNumberOfArrays())]
        one = [a for a in one if a is not None and a.GetNumberOfComponents() == 1]
        scalars = one[0] if len(one) == 1 else None
    if scalars is None or scalars.GetNumberOfComponents() != 1:
        raise BadMesh(f"{path}: no point scalar array (one component per point)")
    s = ns.vtk_to_numpy(scalars).astype(np.float64)
    if not np.all(np.isfinite(s)):
        raise BadMesh(f"{path}: the point scalar has non-finite values")
    pts = ns.vtk_to_numpy(grid.GetPoints().GetData()).astype(np.float64)
    conn = ns.vtk_to_numpy(grid.GetCells().GetConnectivityArray()).astype(np.int64)
    tets = conn.reshape(-1, 4)
    try:
        npts, ns_scalar, srange = normalise(pts, s)
    except ValueError as e:
        raise BadMesh(f"{path}: {e}") from None

    out = vtk.vtkUnstructuredGrid()
    points = vtk.vtkPoints()
    points.SetDataTypeToDouble()
    points.SetData(ns.numpy_to_vtk(npts, deep=True))
    out.SetPoints(points)
    out.SetCells(vtk.VTK_TETRA, grid.GetCells())
    arr = ns.numpy_to_vtk(ns_scalar, deep=True)
    arr.SetName("scalar")
    out.GetPointData().SetScalars(arr)
    return out, npts, tets, srange


def build_property(vtk, lmax: float, edge_width: float | None = None):
    colour = vtk.vtkColorTransferFunction()
    colour.SetColorSpaceToRGB()
    colour.ClampingOn()
    for s, (r, g, b) in colour_nodes(edge_width):
        colour.AddRGBPoint(s, r, g, b)
    opacity = vtk.vtkPiecewiseFunction()
    opacity.AddPoint(0.0, EXTINCTION)
    opacity.AddPoint(1.0, EXTINCTION)
    prop = vtk.vtkVolumeProperty()
    prop.SetColor(colour)
    prop.SetScalarOpacity(opacity)
    prop.SetScalarOpacityUnitDistance(lmax)
    prop.ShadeOff()
    prop.IndependentComponentsOn()
    prop.SetInterpolationTypeToLinear()
    return prop


def build_mapper(vtk, mapper: str, threads: int):
    """The mapper and its integrator (None for ZSweep's automatic choice), and the thread count it
    actually uses."""
    if mapper == "zsweep":
        m = vtk.vtkUnstructuredGridVolumeZSweepMapper()
        integrator = vtk.vtkUnstructuredGridPreIntegration()
        used = 1  # ZSweep has no threads
    else:
        m = vtk.vtkUnstructuredGridVolumeRayCastMapper()
        if mapper == "bunyk-preint":
            integrator = vtk.vtkUnstructuredGridPreIntegration()
        else:
            integrator = vtk.vtkUnstructuredGridLinearRayIntegrator()
        # The mapper's own vtkMultiThreader splits the image rows over this many threads.
        m.SetNumberOfThreads(threads)
        used = m.GetNumberOfThreads()
    m.SetRayIntegrator(integrator)
    m.SetAutoAdjustSampleDistances(0)  # else VTK coarsens the image to meet a frame rate
    m.SetImageSampleDistance(1.0)
    m.SetIntermixIntersectingGeometry(0)
    return m, integrator, used


def cast_rays(vtk, mapper, integrator, scalars, size: int):
    """VTK's per-pixel loop of vtkUnstructuredGridVolumeRayCastMapper, run with the mapper's own ray
    iterator and integrator after a frame: the float RGBA of every ray before VTK's 8-bit clamp,
    with the same stop at opacity 0.99. Returns an (N, N, 4) float32 array in VTK's bottom-up row
    order (a ray whose opacity is NaN keeps NaN here; the mapper stores it as empty) and the
    number of rays whose traversal returned a NaN scalar or length, which the pre-integration
    table's clamped lookup hides."""
    import numpy as np
    from vtkmodules.util import numpy_support as ns

    iterator = mapper.GetRayCastFunction().NewIterator()
    if iterator is None:
        raise RuntimeError("the Bunyk ray cast function is not initialised (no frame rendered)")
    lengths = vtk.vtkDoubleArray()
    near = vtk.vtkDataArray.CreateDataArray(scalars.GetDataType())
    far = vtk.vtkDataArray.CreateDataArray(scalars.GetDataType())
    image = np.zeros((size, size, 4), dtype=np.float32)
    nan_rays = 0
    for y in range(size):
        for x in range(size):
            iterator.SetBounds(0.0, 1.0)
            iterator.Initialize(x, y)
            colour = [0.0, 0.0, 0.0, 0.0]
            bad = False
            while True:
                n = iterator.GetNextIntersections(None, lengths, scalars, near, far)
                if n < 1:
                    break
                if not bad:
                    # the arrays are resized by each call, so their views are made anew
                    total = ns.vtk_to_numpy(lengths).sum()
                    total += ns.vtk_to_numpy(near).sum() + ns.vtk_to_numpy(far).sum()
                    bad = bool(np.isnan(total))
                integrator.Integrate(lengths, near, far, colour)
                if not colour[3] < 0.99:
                    break
            nan_rays += bad
            if colour[3] > 0.0 or math.isnan(colour[3]):
                image[y, x] = colour
    return image, nan_rays


def display_filter(image8):
    """What VTK's ray-cast image display makes of a ray image of the window's size: a texture read
    with linear filtering whose first and last texel centres fall on the viewport's edges, so
    window pixel k samples texel position (k + 1/2)(N - 1)/N. Bottom-up (N, N, C) in, same out, as
    floats in the input's units."""
    import numpy as np

    n = image8.shape[0]
    t = (np.arange(n) + 0.5) * (n - 1) / n
    lo = np.floor(t).astype(int)
    hi = np.minimum(lo + 1, n - 1)
    w = (t - lo)[:, None, None]
    img = image8.astype(np.float64)
    rows = img[lo] * (1 - w) + img[hi] * w
    w = (t - lo)[None, :, None]
    return rows[:, lo] * (1 - w) + rows[:, hi] * w


def read_window(vtk, window, size: int):
    """The window's RGBA as an (N, N, 4) uint8 array, bottom-up rows."""
    import numpy as np
    from vtkmodules.util import numpy_support as ns

    grab = vtk.vtkWindowToImageFilter()
    grab.SetInput(window)
    grab.SetInputBufferTypeToRGBA()
    grab.ReadFrontBufferOff()
    grab.ShouldRerenderOff()  # read the last timed frame; a new one would cost a frame's time
    grab.Update()
    img = grab.GetOutput()
    nx, ny, _ = img.GetDimensions()
    data = ns.vtk_to_numpy(img.GetPointData().GetScalars()).reshape(ny, nx, 4)
    if (nx, ny) != (size, size):
        raise RuntimeError(f"the window is {nx} x {ny}, not {size} x {size}")
    return np.array(data, dtype=np.uint8)


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    p = argparse.ArgumentParser(
        prog="python -m analysis.peers.vtk_runner",
        description="Render a tet mesh with VTK's unstructured-grid volume mappers in the "
        "peer-vfray scene and time each frame.",
    )
    p.add_argument(
        "--mesh", required=True, help="legacy VTK unstructured grid of tets, one point scalar"
    )
    p.add_argument("--mapper", required=True, choices=MAPPERS)
    p.add_argument("--size", type=int, default=512, help="N for an N x N image")
    p.add_argument(
        "--threads",
        type=int,
        default=1,
        help="threads of the Bunyk mapper's vtkMultiThreader (image rows split over them); "
        "ZSweep is single-threaded",
    )
    p.add_argument(
        "--frames", type=int, default=3, help="frames to render; the first is reported apart"
    )
    p.add_argument("--out", required=True, help="result JSON")
    p.add_argument(
        "--image", help="float32 (N, N, 4) .npy: RGB in [0, 1] and alpha, row 0 at y = -1"
    )
    p.add_argument("--png", help="8-bit RGB PNG, row 0 at y = -1")
    p.add_argument(
        "--image-source",
        choices=("rays", "window"),
        default="rays",
        help="rays (Bunyk only; ZSweep always reads the window): re-cast every ray with VTK's "
        "iterator and integrator after the timed frames for the float values before VTK's clamp, "
        "which costs about a frame's time more in Python; window: read the window back (8 bits, "
        "filtered by VTK's texture display)",
    )
    p.add_argument(
        "--band-edge-width",
        type=float,
        default=BAND_EDGE_WIDTH,
        help=f"width in s' of the colour ramp at each band edge (default {BAND_EDGE_WIDTH:g})",
    )
    a = p.parse_args(argv)
    if a.size < 2:
        p.error("--size must be at least 2")
    if a.threads < 1:
        p.error("--threads must be at least 1")
    if a.frames < 1:
        p.error("--frames must be at least 1")
    return a


def main(argv: list[str] | None = None) -> int:
    args = parse_args(argv)
    try:
        import numpy as np

        vtk = import_vtk()
    except ImportError:
        print(NO_VTK_MESSAGE, file=sys.stderr)
        return EXIT_NO_VTK

    try:
        grid, points, tets, srange = load_mesh(vtk, args.mesh)
    except BadMesh as e:
        print(f"vtk_runner: {e}", file=sys.stderr)
        return EXIT_BAD_MESH
    lmax = longest_edge(points, tets)
    if not lmax > 0.0:
        print(f"vtk_runner: {args.mesh}: every tet edge has length 0", file=sys.stderr)
        return EXIT_BAD_MESH

    # The software OpenGL of the window only draws the finished image; keep it in this thread so
    # that the process's CPU time is the mapper's.
    os.environ.setdefault("LP_NUM_THREADS", "0")
    try:
        window = open_window(vtk, args.size)
    except RuntimeError as e:
        print(f"vtk_runner: {e}", file=sys.stderr)
        return EXIT_NO_WINDOW

    prop = build_property(vtk, lmax, args.band_edge_width)
    mapper, integrator, threads_used = build_mapper(vtk, args.mapper, args.threads)
    mapper.SetInputData(grid)
    volume = vtk.vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(prop)

    renderer = vtk.vtkRenderer()
    renderer.SetBackground(0.0, 0.0, 0.0)
    renderer.SetBackgroundAlpha(0.0)
    renderer.AddVolume(volume)
    window.AddRenderer(renderer)
    cam_setup = camera_setup(args.size)
    camera = renderer.GetActiveCamera()
    camera.ParallelProjectionOn()
    camera.SetPosition(*cam_setup["position"])
    camera.SetFocalPoint(*cam_setup["focal_point"])
    camera.SetViewUp(*cam_setup["view_up"])
    camera.SetParallelScale(cam_setup["parallel_scale"])
    camera.SetClippingRange(*cam_setup["clipping_range"])

    rss_before = current_rss_bytes()
    frames = []
    for _ in range(args.frames):
        w0 = time.perf_counter()
        c0 = time.process_time()
        window.Render()
        c1 = time.process_time()
        w1 = time.perf_counter()
        frames.append({"wall_s": w1 - w0, "cpu_s": c1 - c0})
    median_wall, median_cpu = medians(frames)
    peak_rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024  # before the re-cast

    if args.mapper == "zsweep" or args.image_source == "window":
        image_source = "window"
        window8 = read_window(vtk, window, args.size)
        image = window8.astype(np.float32) / np.float32(255.0)
        nan_pixels = None
    else:
        image_source = "rays"
        image, nan_rays = cast_rays(
            vtk, mapper, integrator, grid.GetPointData().GetScalars(), args.size
        )
        nan_pixels = int(np.count_nonzero(np.isnan(image).any(axis=2)))
        # The re-cast rays, converted to 8 bits and filtered as VTK displays them, must give the
        # window that VTK drew: the largest difference, in 8-bit levels, proves the float image
        # is VTK's own (a level or so is the filter's rounding).
        shown = read_window(vtk, window, args.size).astype(np.float64)
        rays8 = np.dstack([to_8bit(image[..., :3]), to_8bit(image[..., 3:])])
        window_check = float(np.abs(display_filter(rays8) - shown).max())
    image = np.flipud(image)  # VTK's rows go bottom-up; output row 0 is y = -1
    covered = int(np.count_nonzero(np.nan_to_num(image[..., 3]) > 0))
    clamped = np.clip(np.nan_to_num(image, nan=0.0), 0.0, 1.0).astype(np.float32)

    result = {
        "mapper": args.mapper,
        "vtk_version": vtk.vtkVersion.GetVTKVersion(),
        "threads": threads_used,
        "threads_requested": args.threads,
        "threads_control": "vtkUnstructuredGridVolumeRayCastMapper.SetNumberOfThreads (its "
        "vtkMultiThreader interleaves image rows)"
        if args.mapper != "zsweep"
        else "none: vtkUnstructuredGridVolumeZSweepMapper is single-threaded",
        "mapper_class": mapper.GetClassName(),
        "integrator": integrator.GetClassName(),
        "size": args.size,
        "frames": frames,
        "first_wall_s": frames[0]["wall_s"],
        "first_cpu_s": frames[0]["cpu_s"],
        "median_wall_s": median_wall,
        "median_cpu_s": median_cpu,
        "peak_rss_bytes": peak_rss,
        "rss_before_frames_bytes": rss_before,
        "mesh": str(args.mesh),
        "mesh_tets": int(tets.shape[0]),
        "mesh_points": int(points.shape[0]),
        "scalar_range": list(srange),
        "longest_edge": lmax,
        "extinction_per_world_unit": EXTINCTION / lmax,
        "scalar_opacity": EXTINCTION,
        "scalar_opacity_unit_distance": lmax,
        "camera": {k: list(v) if isinstance(v, tuple) else v for k, v in cam_setup.items()},
        "image_source": image_source,
        "covered_pixels": covered,
        "nan_pixels": nan_pixels,
        "nan_rays": None if image_source == "window" else nan_rays,
        "window_check_max_levels": None if image_source == "window" else window_check,
        "opengl_window": window.GetClassName(),
        "band_edge_width": args.band_edge_width,
        "differences": differences(args.mapper, image_source, args.band_edge_width),
    }
    if nan_pixels is None:
        result["nan_pixels_note"] = (
            "the image is the window's: VTK's 8-bit image has no NaN (ZSweep's float image is "
            "not exposed)"
        )

    if args.image:
        write_npy(args.image, clamped)
    if args.png:
        # the window's own bytes for ZSweep; VTK's conversion of the re-cast rays for Bunyk
        rgb8 = np.flipud(window8)[..., :3] if image_source == "window" else to_8bit(image[..., :3])
        write_atomic_bytes(args.png, png_bytes(rgb8))
    write_atomic_bytes(args.out, (json.dumps(result, indent=2) + "\n").encode())
    window.Finalize()
    return 0


if __name__ == "__main__":
    sys.exit(main())
