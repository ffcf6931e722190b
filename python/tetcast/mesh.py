"""tetcast.Mesh: a validated tetrahedral or hexahedral mesh held by the C++ core, with one scalar per
vertex, and the ways to make one (numpy arrays, meshio, pyvista, files)."""

from __future__ import annotations

import json
import os
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from tetcast import _core
from tetcast._core import TetcastError
from tetcast.cell_blocks import VTK_NAMES, SortedCells, sort_blocks

# What the C++ reads itself (io/mesh_io.h); anything else goes through meshio.
NATIVE_SUFFIXES = {".off", ".toff", ".vtk", ".tcm"}


class Mesh:
    """A mesh as the renderers see it. Made by :meth:`from_arrays`, :meth:`from_meshio`,
    :meth:`from_pyvista`, :func:`tetcast.read` or :func:`tetcast.read_plot3d`; validated and
    oriented as the CLI does (inverted cells fixed, zero-volume ones counted in :meth:`info`).

    ``points``, ``point_scalars``, ``tets`` and ``hexes`` are read-only numpy views of the core's
    own arrays (no copy); they live as long as the mesh."""

    def __init__(self, core: _core.Mesh) -> None:
        if not isinstance(core, _core.Mesh):
            raise TypeError("tetcast.Mesh is made with Mesh.from_arrays, from_meshio, from_pyvista or tetcast.read")
        self._core = core

    # --- making one ----------------------------------------------------------------------------

    @classmethod
    def from_arrays(
        cls,
        points: Any,
        cells: Any,
        point_scalars: Any,
        scalar_name: str = "scalar",
        source: str = "arrays",
    ) -> Mesh:
        """A mesh from numpy arrays: ``points`` (N, 3) float64 or float32; ``cells`` an (M, 4)
        array of tetrahedra, an (M, 8) array of hexahedra (VTK order), or a sequence of such
        arrays (any integer dtype); ``point_scalars`` (N,) float64 or float32. Arrays must be
        C-contiguous; a float64 array is read straight from its buffer into the core's storage
        (one copy, the core's own). Bad arrays raise ValueError naming the argument."""
        tets, hexes = _split_cells(cells)
        return cls(_core.mesh_from_arrays(_array(points, "points"), _array(point_scalars, "point_scalars"),
                                          tets, hexes, scalar_name, source))

    @classmethod
    def from_meshio(cls, m: Any, scalar: str | None = None, source: str | None = None) -> Mesh:
        """A mesh from a ``meshio.Mesh``: its tetra and hexahedron cells, the point array ``scalar``
        (default: the first one-component point array). Lower-dimensional cells (boundary triangles,
        lines) are dropped; other volume cells are refused (TetcastError naming each type and count)."""
        source = source or "meshio mesh"
        cells = sort_blocks((block.type, block.data) for block in m.cells)
        return cls._from_sorted(np.asarray(m.points), cells, dict(m.point_data), scalar, source)

    @classmethod
    def from_pyvista(cls, grid: Any, scalar: str | None = None, source: str | None = None) -> Mesh:
        """A mesh from a pyvista dataset (an UnstructuredGrid, or anything with
        ``cast_to_unstructured_grid``: ImageData, StructuredGrid, ...); voxels become hexahedra.
        The point array ``scalar`` (default: the active scalars, else the first one-component one)."""
        source = source or f"pyvista {type(grid).__name__}"
        if not hasattr(grid, "cells_dict") and hasattr(grid, "cast_to_unstructured_grid"):
            grid = grid.cast_to_unstructured_grid()
        cells = sort_blocks((VTK_NAMES.get(int(t), f"VTK cell type {int(t)}"), c) for t, c in grid.cells_dict.items())
        point_data = {name: grid.point_data[name] for name in grid.point_data.keys()}
        if scalar is None:
            active = getattr(grid.point_data, "active_scalars_name", None)
            if active in point_data and np.asarray(point_data[active]).ndim == 1:
                scalar = active
        points = np.asarray(grid.points)
        return cls._from_sorted(points, cells, point_data, scalar, source)

    @classmethod
    def _from_sorted(cls, points: np.ndarray, cells: SortedCells, point_data: Mapping[str, Any],
                     scalar: str | None, source: str) -> Mesh:
        cells.check(source)
        for note in cells.notes():
            print(f"tetcast: {source}: {note}", file=sys.stderr)
        name, values = _point_scalar(point_data, scalar, source)
        tets, hexes = cells.joined("tets"), cells.joined("hexes")
        core = _core.mesh_from_arrays(np.ascontiguousarray(points, dtype=np.float64),
                                      np.ascontiguousarray(values, dtype=np.float64),
                                      None if tets is None else _array(tets, "tets"),
                                      None if hexes is None else _array(hexes, "hexes"), name, source)
        return cls(core)

    # --- what it is ------------------------------------------------------------------------------

    @property
    def points(self) -> np.ndarray:
        return self._core.points

    @property
    def point_scalars(self) -> np.ndarray:
        return self._core.point_scalars

    @property
    def tets(self) -> np.ndarray:
        return self._core.tets

    @property
    def hexes(self) -> np.ndarray:
        return self._core.hexes

    @property
    def scalar_name(self) -> str:
        return self._core.scalar_name

    @property
    def source(self) -> str:
        """The file it was read from, or what made it ("arrays", "meshio mesh", ...)."""
        return self._core.source

    def info(self) -> dict[str, Any]:
        """What ``tetcast info MESH --json`` prints: counts, bounds, scalar range, warnings, bytes."""
        return json.loads(self._core.info_json())

    def save(self, path: str | os.PathLike[str]) -> None:
        """Writes the mesh: ``.tcm`` (tetcast's binary format), or ``.off`` / ``.vtk`` (written
        atomically, as the CLI writes them)."""
        self._core.save(os.fspath(path))

    def __repr__(self) -> str:
        return (f"<tetcast.Mesh {self.source}: {len(self.points)} vertices, {len(self.tets)} tets, "
                f"{len(self.hexes)} hexes, scalar {self.scalar_name}>")


def read(path: str | os.PathLike[str], scalar: str | None = None) -> Mesh:
    """Reads a mesh file: ``.tcm``, ``.off``, ASCII legacy ``.vtk`` and ``synth:NAME`` by the C++
    readers (exactly as the CLI reads them); any other format meshio reads (``.vtu``, Gmsh ``.msh``,
    ``.xdmf``, Exodus ``.e``, binary legacy ``.vtk``, ...) through meshio. ``scalar``: the point
    array to use."""
    text = os.fspath(path)
    if text.startswith("synth:") or (Path(text).suffix.lower() in NATIVE_SUFFIXES and not _binary_legacy_vtk(text)):
        return Mesh(_core.read_mesh(text, scalar or ""))
    if not Path(text).is_file():
        raise TetcastError(f"{text}: no such file")
    try:
        import meshio
    except ImportError as e:
        raise ImportError(f"reading {text} needs meshio (pip install meshio); tetcast itself reads "
                          f".tcm, .off and legacy .vtk") from e
    try:
        m = meshio.read(text)
    # meshio raises many types (ReadError, KeyError, ValueError, ...), and its XML readers call
    # sys.exit on a parse error: each is this file's fault, not the caller's program's.
    except (Exception, SystemExit) as e:
        raise TetcastError(f"{text}: meshio cannot read it: {type(e).__name__}: {e}") from e
    return Mesh.from_meshio(m, scalar=scalar, source=text)


def _binary_legacy_vtk(path: str) -> bool:
    """A legacy VTK file in binary (its third line says so), which only meshio reads."""
    if not path.lower().endswith(".vtk"):
        return False
    try:
        with open(path, "rb") as f:
            lines = [f.readline(256) for _ in range(3)]
    except OSError:
        return False  # the C++ reader names the problem
    return lines[0].startswith(b"# vtk DataFile") and lines[2].strip().upper() == b"BINARY"


def read_plot3d(grid: str | os.PathLike[str], solution: str | os.PathLike[str], scalar: str = "density",
                cells: str = "tets") -> Mesh:
    """A PLOT3D grid and solution as ``tetcast mesh plot3d`` makes them: 5 tets per hex
    (``cells="tets"``, the thesis's meshes) or the hexes themselves (``cells="hex"``)."""
    return Mesh(_core.read_plot3d(os.fspath(grid), os.fspath(solution), scalar, cells))


def _array(value: Any, name: str) -> Any:
    """numpy arrays pass as they are (their layout is checked by the core binding); other
    sequences become arrays first."""
    if not isinstance(value, np.ndarray):
        try:
            value = np.asarray(value)
        except (TypeError, ValueError) as e:
            raise ValueError(f"{name} is not an array: {e}") from e
    if value.dtype == object:
        raise ValueError(f"{name} has dtype object; expected a numeric array")
    if not value.dtype.isnative:
        # Big-endian data (binary legacy VTK, some HDF5 files): the core reads native numbers only.
        value = value.astype(value.dtype.newbyteorder("="))
    return value


def _split_cells(cells: Any) -> tuple[Any, Any]:
    """(tets, hexes) from one (M, 4) or (M, 8) array or a sequence of them."""
    blocks = ([cells] if isinstance(cells, np.ndarray)
              else list(cells) if isinstance(cells, Sequence) and not isinstance(cells, (str, bytes)) else None)
    if blocks is None:
        raise ValueError(f"cells must be an (M, 4) or (M, 8) array or a list of them, not {type(cells).__name__}")
    if blocks and not isinstance(blocks[0], np.ndarray) and np.ndim(blocks[0]) == 1:
        blocks = [cells]  # one block given as a nested list
    tets, hexes = [], []
    for i, block in enumerate(blocks):
        a = _array(block, "cells")
        width = a.shape[1] if a.ndim == 2 else None
        if width == 4:
            tets.append(a)
        elif width == 8:
            hexes.append(a)
        else:
            raise ValueError(f"cells{'' if len(blocks) == 1 else f'[{i}]'} has shape {a.shape}; expected (M, 4) "
                             f"tetrahedra or (M, 8) hexahedra (other cell types are not supported)")
    return _one(tets, "tets"), _one(hexes, "hexes")


def _one(blocks: list[Any], name: str) -> Any:
    if not blocks:
        return None
    if len(blocks) == 1:
        return blocks[0]
    if len({b.dtype for b in blocks}) != 1:
        raise ValueError(f"the {name} blocks of cells have different dtypes")
    return np.concatenate(blocks)


def _point_scalar(point_data: Mapping[str, Any], scalar: str | None, source: str) -> tuple[str, np.ndarray]:
    """The named point array, or the first one with one value per point."""
    def one_component(a: Any) -> np.ndarray | None:
        a = np.asarray(a)
        if a.ndim == 2 and a.shape[1] == 1:
            a = a[:, 0]
        return a if a.ndim == 1 and a.dtype.kind in "fiu" else None

    if scalar is not None:
        if scalar not in point_data:
            raise TetcastError(f"{source}: has no point array '{scalar}' (point arrays: "
                               f"{', '.join(point_data) or 'none'})")
        values = one_component(point_data[scalar])
        if values is None:
            raise TetcastError(f"{source}: point array '{scalar}' has shape {np.shape(point_data[scalar])}; "
                               f"expected one value per point")
        return scalar, values
    for name, a in point_data.items():
        if name.startswith(("gmsh:", "vtkOriginal", "vtkGhost")):
            continue
        values = one_component(a)
        if values is not None:
            return name, values
    raise TetcastError(f"{source}: has no point array with one value per point to render (point arrays: "
                       f"{', '.join(point_data) or 'none'}); tetcast needs a scalar at the vertices")
