"""Cells of other programs' meshes (meshio's cell-type names, VTK's type ids) as the tetrahedra
and hexahedra tetcast renders.

What is kept: linear tetrahedra and hexahedra, and VTK voxels (a hexahedron with its vertices in
another order, reordered exactly). What is dropped, with a note: cells of lower dimension (the
vertices, lines, triangles and quads that Gmsh and Exodus files carry for their boundaries and
groups); they bound the volume but hold none of it. What is refused, naming each type and its count:
every other volume cell (wedges, pyramids, quadratic and polyhedral cells). No split is made:
splitting a wedge or a pyramid into tetrahedra is exact for its shape but not for the field inside
it (linear across each tetrahedron rather than the cell's own interpolation), and a quadratic
cell's mid-edge nodes are more than tetcast's linear cells can hold.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field

import numpy as np

from tetcast._core import TetcastError

# meshio's names of the cells tetcast renders, as the vertex count they have.
KEPT = {"tetra": 4, "hexahedron": 8}
LOWER_DIMENSION = {
    "vertex", "line", "line3", "line4", "polyline", "triangle", "triangle6", "triangle7", "triangle10",
    "quad", "quad8", "quad9", "polygon",
}
# VTK type ids (vtkCellType.h) and the meshio names they go by.
VTK_NAMES = {
    1: "vertex", 2: "polyvertex", 3: "line", 4: "polyline", 5: "triangle", 6: "triangle_strip",
    7: "polygon", 8: "pixel", 9: "quad", 10: "tetra", 11: "voxel", 12: "hexahedron", 13: "wedge",
    14: "pyramid", 15: "pentagonal_prism", 16: "hexagonal_prism", 21: "line3", 22: "triangle6",
    23: "quad8", 24: "tetra10", 25: "hexahedron20", 26: "wedge15", 27: "pyramid13", 28: "quad9",
    29: "hexahedron27", 42: "polyhedron",
}
VTK_LOWER_DIMENSION = {"polyvertex", "triangle_strip", "pixel"}
# A voxel's vertices 0..7 in VTK's hexahedron order (a voxel numbers its vertices x fastest, then
# y, then z; a hexahedron goes round each face).
VOXEL_TO_HEX = [0, 1, 3, 2, 4, 5, 7, 6]


@dataclass
class SortedCells:
    """The tets and hexes of a mesh, and what was left out of it."""

    tets: list[np.ndarray] = field(default_factory=list)
    hexes: list[np.ndarray] = field(default_factory=list)
    dropped: dict[str, int] = field(default_factory=dict)   # lower-dimensional cells by type
    refused: dict[str, int] = field(default_factory=dict)   # volume cells tetcast cannot render

    def add(self, cell_type: str, connectivity: np.ndarray) -> None:
        data = np.asarray(connectivity)
        count = len(data)
        if count == 0:
            return
        if cell_type == "voxel":
            self.hexes.append(np.ascontiguousarray(data.reshape(count, 8)[:, VOXEL_TO_HEX]))
        elif cell_type in KEPT:
            (self.tets if cell_type == "tetra" else self.hexes).append(data.reshape(count, KEPT[cell_type]))
        elif cell_type in LOWER_DIMENSION or cell_type in VTK_LOWER_DIMENSION:
            self.dropped[cell_type] = self.dropped.get(cell_type, 0) + count
        else:
            self.refused[cell_type] = self.refused.get(cell_type, 0) + count

    def check(self, source: str) -> None:
        """Raises TetcastError naming every refused cell type and its count."""
        if self.refused:
            kinds = ", ".join(f"{n} {t}" for t, n in sorted(self.refused.items()))
            raise TetcastError(
                f"{source}: has cells tetcast cannot render: {kinds}. tetcast renders linear tetrahedra "
                f"and hexahedra only; wedges, pyramids, quadratic and polyhedral cells are refused rather "
                f"than split, since no split keeps their interpolation (docs/python.md)"
            )
        if not self.tets and not self.hexes:
            dropped = ", ".join(f"{n} {t}" for t, n in sorted(self.dropped.items())) or "no cells"
            raise TetcastError(f"{source}: has no tetrahedra and no hexahedra ({dropped}); there is nothing to render")

    def notes(self) -> list[str]:
        return [f"dropped {n} {t} cells (lower-dimensional: boundaries or groups, no volume)"
                for t, n in sorted(self.dropped.items())]

    def joined(self, kind: str) -> np.ndarray | None:
        blocks = self.tets if kind == "tets" else self.hexes
        if not blocks:
            return None
        return np.ascontiguousarray(np.concatenate(blocks)) if len(blocks) > 1 else np.ascontiguousarray(blocks[0])


def sort_blocks(blocks: Iterable[tuple[str, np.ndarray]]) -> SortedCells:
    cells = SortedCells()
    for cell_type, connectivity in blocks:
        cells.add(cell_type, connectivity)
    return cells
