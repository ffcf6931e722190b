"""`python -m tetcast import FILE -o OUT.tcm`: any tetrahedral or hexahedral mesh file meshio reads
(.vtu, XML .vtk, Gmsh .msh 2 and 4, .xdmf, Exodus .e, ...) written as a tetcast mesh. The C++
CLI's `tetcast mesh import` runs this. Exit status 0, or 2 with the reason for input tetcast
cannot use, as the CLI's."""

from __future__ import annotations

import argparse
import sys

from tetcast._core import TetcastError
from tetcast.mesh import read


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(prog="python -m tetcast import",
                                     description="Import a mesh file that meshio reads as a tetcast mesh")
    parser.add_argument("input", help="mesh file in any format meshio reads")
    parser.add_argument("-o", "--output", required=True, help="output mesh (.tcm; .off and .vtk also work)")
    parser.add_argument("--scalar", help="point array to use as the scalar (default: the file's first)")
    args = parser.parse_args(argv)
    try:
        mesh = read(args.input, scalar=args.scalar)
        mesh.save(args.output)
    except (TetcastError, ValueError) as e:
        print(f"tetcast import: error: {e}", file=sys.stderr)
        return 2
    print(f"tetcast import: wrote {args.output} ({len(mesh.points)} vertices, {len(mesh.tets)} tets, "
          f"{len(mesh.hexes)} hexes; scalar {mesh.scalar_name})", file=sys.stderr)
    return 0
