"""tetcast from Python: the C++ renderers of the tetcast CLI on meshes from numpy, meshio, pyvista
or files, each frame an (H, W, 4) float32 array with its statistics and memory.

    import tetcast
    mesh = tetcast.read("blunt.vtu")                  # any format the C++ or meshio reads
    frame = tetcast.render(mesh, algorithm="evfray", size=512)
    frame.image                                       # (512, 512, 4) float32, RGB in [0, 1] and alpha

See docs/python.md for the whole interface.
"""

from tetcast._core import RefusedError, TetcastError
from tetcast.mesh import Mesh, read, read_plot3d
from tetcast.render import Frame, algorithms, image_error, render

__all__ = ["Frame", "Mesh", "RefusedError", "TetcastError", "algorithms", "image_error", "read", "read_plot3d", "render"]
