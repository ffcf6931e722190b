"""Speed against accuracy on a mesh of your own: every renderer of tetcast on one .vtu (or any
file tetcast.read takes), its image, its error against the exact `reference` renderer and its
frame time, as one matplotlib figure.

    python examples/speed_accuracy.py MESH.vtu [--scalar NAME] [--size 256] [--threads 2] [-o out.png]

Without a mesh it renders tetcast's synthetic box (synth:box). speed_accuracy.ipynb is the same
as a notebook (it calls figure() below). The renderers that cannot draw the
mesh (the tets-only ones on hexahedra, say) are listed with the reason instead of an image.
"""

from __future__ import annotations

import argparse
import math

import matplotlib.pyplot as plt

import tetcast


def figure(mesh: tetcast.Mesh, size: int = 256, threads: int = 1):
    """The figure, and (name, frame or None, error dict or the reason it was not drawn) per renderer."""
    reference = tetcast.render(mesh, "reference", size=size, threads=threads)
    rows = []
    for a in tetcast.algorithms():
        if not a["available"] or a["name"] == "reference":
            continue
        try:
            frame = tetcast.render(mesh, a["name"], size=size, threads=threads)
        except (tetcast.TetcastError, tetcast.RefusedError) as e:
            rows.append((a["name"], None, str(e)))
            continue
        rows.append((a["name"], frame, tetcast.image_error(frame, reference)))

    drawn = [r for r in rows if r[1] is not None]
    columns = 4
    lines = math.ceil((len(drawn) + 1) / columns)
    fig = plt.figure(figsize=(3 * columns, 3 * lines + 3.5))
    grid = fig.add_gridspec(lines + 1, columns, height_ratios=[1] * lines + [1.2])
    panels = [("reference (exact)", reference, None)] + drawn
    for i, (name, frame, error) in enumerate(panels):
        ax = fig.add_subplot(grid[i // columns, i % columns])
        ax.imshow(frame.image[..., :3].clip(0, 1))  # row 0 is the top row, as in the PNG
        caption = f"{frame.times['frame']:.3f} s"
        if error is not None:
            caption += f", RMSE {error['rmse']:.2g}"
        ax.set_title(f"{name}\n{caption}", fontsize=9)
        ax.axis("off")
    ax = fig.add_subplot(grid[lines, :])
    for name, frame, error in drawn:
        rmse = max(error["rmse"], 1e-12)  # an image identical to the reference's, on the log axis
        ax.scatter(frame.times["frame"], rmse, label=name)
        ax.annotate(name, (frame.times["frame"], rmse), fontsize=8, xytext=(4, 2), textcoords="offset points")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("frame time (s)")
    ax.set_ylabel("RMSE against reference")
    ax.set_title(f"{mesh.source}: {len(mesh.tets)} tets, {len(mesh.hexes)} hexes, {size}x{size}, "
                 f"{threads} thread(s)", fontsize=9)
    fig.tight_layout()
    return fig, rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("mesh", nargs="?", default="synth:box", help="mesh file (default: synth:box)")
    parser.add_argument("--scalar", help="point array to render (default: the file's first)")
    parser.add_argument("--size", type=int, default=256, help="image width and height")
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("-o", "--output", default="speed_accuracy.png", help="figure to write")
    args = parser.parse_args()
    plt.switch_backend("Agg")  # a file, not a window (in a notebook the figure shows inline)
    mesh = tetcast.read(args.mesh, scalar=args.scalar)
    print(mesh)
    fig, rows = figure(mesh, args.size, args.threads)
    fig.savefig(args.output, dpi=100)
    for name, _, error in rows:
        if isinstance(error, str):
            print(f"{name}: not drawn: {error}")
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
