"""The input files of the authors' ``vfRayCPU``, written by tetcast from its own mesh.

The program reads ``NAME.off`` (tetcast's ``mesh convert`` writes it) and, beside it, four files that
it otherwise precomputes on first use with a loop over vertices times tets (minutes for spx2):

``NAME.con``   ``numExtFaces`` and ``numTets`` on two lines, then per tet the 4 neighbours through
               its faces; face f of a tet is its vertices (f, f+1, f+2) mod 4, and a boundary face
               names the tet itself. Where more than two tets share a face (duplicated cells), the
               program takes the lowest other tet id, and so does this writer.
``NAME.extf``  the number of boundary faces, then one ``tet face`` line each, in tet then face order.
``NAME.tf``    ``256``, then 256 lines ``r g b tau`` (the authors' four flat bands, tau 0.2).
``NAME.lmt``   ``maxEdgeLength maxZ minZ`` of the normalised mesh (bounding box centred, divided by
               its largest half-extent), in the program's float arithmetic.

Numbers are printed as the program's iostreams print them (six significant digits), so that the
files equal the program's own (tests/python/test_peers_authors.py checks that where the source is
present).
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from analysis.atomic import write_text

# The authors' transfer function: index floor(255 s), four bands of 64 entries, extinction 0.2.
BANDS = ((1.0, 0.0, 0.0), (1.0, 1.0, 0.0), (0.0, 1.0, 1.0), (0.0, 0.0, 1.0))
TAU = 0.2


class OffError(ValueError):
    """The OFF file is not the tetrahedral OFF that tetcast writes."""


def read_off(path: str | os.PathLike[str]) -> tuple[np.ndarray, np.ndarray]:
    """(vertices as V x 4 float64: x y z s, tets as T x 4 int64) of a tetrahedral OFF file."""
    tokens = Path(path).read_bytes().split()
    if len(tokens) < 2:
        raise OffError(f"{path}: no 'nverts ntets' header")
    try:
        nv, nt = int(tokens[0]), int(tokens[1])
    except ValueError:
        raise OffError(f"{path}: header is not two integers") from None
    need = 2 + 4 * nv + 4 * nt
    if nv < 0 or nt < 0 or len(tokens) != need:
        raise OffError(f"{path}: {len(tokens)} numbers for {nv} vertices and {nt} tets of 4 indices "
                       f"(expected {need}; a mesh with hexahedra cannot be given to the authors' code)")
    verts = np.array(tokens[2:2 + 4 * nv], dtype=np.float64).reshape(nv, 4)
    tets = np.array(tokens[2 + 4 * nv:], dtype=np.int64).reshape(nt, 4)
    if nt and (tets.min() < 0 or tets.max() >= nv):
        raise OffError(f"{path}: a tet index is outside [0, {nv})")
    return verts, tets


def neighbours(tets: np.ndarray) -> np.ndarray:
    """T x 4: the tet across face f of each tet (face f = vertices f, f+1, f+2 mod 4), or the tet
    itself on the boundary; the lowest other tet id where several share the face."""
    t = len(tets)
    faces = np.stack([tets[:, [(f + k) % 4 for k in range(3)]] for f in range(4)], axis=1).reshape(4 * t, 3)
    keys = np.sort(faces, axis=1)
    owner = np.repeat(np.arange(t, dtype=np.int64), 4)
    order = np.lexsort((owner, keys[:, 2], keys[:, 1], keys[:, 0]))
    k = keys[order]
    new_group = np.ones(len(k), dtype=bool)
    new_group[1:] = np.any(k[1:] != k[:-1], axis=1)
    group = np.cumsum(new_group) - 1
    first = np.flatnonzero(new_group)  # index into `order` of each group's first (lowest tet) member
    size = np.diff(np.append(first, len(k)))
    lowest = owner[order][first][group]
    second = np.where(size[group] > 1, owner[order][np.minimum(first[group] + 1, len(k) - 1)], -1)
    me = owner[order]
    other = np.where(lowest != me, lowest, np.where(second >= 0, second, me))
    out = np.empty(4 * t, dtype=np.int64)
    out[order] = other
    return out.reshape(t, 4)


def normalised_float32(verts: np.ndarray) -> np.ndarray:
    """The program's normalizeVertices in its float arithmetic: coordinates centred on the bounding
    box and divided by the largest half-extent, the scalar mapped to [0, 1]."""
    v = verts.astype(np.float32)
    lo, hi = v.min(axis=0), v.max(axis=0)
    # center = (min + max) / 2.0 is evaluated in double and stored in float.
    center = ((lo[:3].astype(np.float64) + hi[:3].astype(np.float64)) / 2.0).astype(np.float32)
    hi_c = (hi[:3] - center).astype(np.float32)
    max_coord = np.float32(max(hi_c[0], max(hi_c[1], hi_c[2])))
    scale = np.float32(1.0 / float(max_coord))
    scale_s = np.float32(1.0 / float(np.float32(hi[3] - lo[3])))
    out = np.empty_like(v)
    out[:, :3] = (v[:, :3] - center) * scale
    out[:, 3] = (v[:, 3] - lo[3]) * scale_s
    return out


def limits(verts: np.ndarray, tets: np.ndarray) -> tuple[float, float, float]:
    """(longest tet edge, max z, min z) of the normalised mesh, as the program's buildLmt computes them."""
    v = normalised_float32(verts)[:, :3]
    longest = np.float32(0)
    for a, b in ((0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)):
        d = v[tets[:, a]] - v[tets[:, b]]
        sq = d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1] + d[:, 2] * d[:, 2]
        longest = max(longest, np.float32(np.sqrt(sq.max(initial=np.float32(0)))))
    z = v[:, 2]
    # The program starts its search at maxZ = -1, minZ = 1.
    return float(longest), float(max(np.float32(-1), z.max())), float(min(np.float32(1), z.min()))


def g6(x: float) -> str:
    """A number as C++ iostreams print a float by default (six significant digits, %g)."""
    return f"{float(np.float32(x)):g}"


def con_text(con: np.ndarray) -> str:
    boundary = int(np.count_nonzero(con == np.arange(len(con))[:, None]))
    lines = [str(boundary), str(len(con))] + [" ".join(map(str, row)) for row in con.tolist()]
    return "\n".join(lines) + "\n"


def extf_text(con: np.ndarray) -> str:
    tet, face = np.nonzero(con == np.arange(len(con))[:, None])
    return "\n".join([str(len(tet))] + [f"{a} {b}" for a, b in zip(tet.tolist(), face.tolist())]) + "\n"


def tf_text() -> str:
    rows = []
    for i in range(256):
        r, g, b = BANDS[i // 64]
        rows.append(" ".join(g6(x) for x in (r, g, b, TAU)))
    return "\n".join(["256"] + rows) + "\n"


def lmt_text(verts: np.ndarray, tets: np.ndarray) -> str:
    return " ".join(g6(x) for x in limits(verts, tets)) + "\n"


def write_inputs(off: str | os.PathLike[str], out_dir: str | os.PathLike[str], name: str) -> dict[str, str]:
    """Copies ``off`` to ``out_dir/NAME.off`` and writes NAME.{con,extf,tf,lmt} beside it (each
    atomically); returns the paths by extension."""
    verts, tets = read_off(off)
    if len(tets) == 0:
        raise OffError(f"{off}: no tets")
    con = neighbours(tets)
    out = Path(out_dir)
    texts = {"off": Path(off).read_text(encoding="utf-8"), "con": con_text(con), "extf": extf_text(con),
             "tf": tf_text(), "lmt": lmt_text(verts, tets)}
    paths = {}
    for ext, text in texts.items():
        paths[ext] = str(out / f"{name}.{ext}")
        write_text(paths[ext], text)
    return paths
