"""Where scenes by name ("default", "blunt", and the files they extend) are found: the directory
$TETCAST_SCENE_DIR, else configs/scenes of the repository this package was built from when it runs
from a checkout, else the copy installed with the package."""

from __future__ import annotations

import os
from pathlib import Path

_HERE = Path(__file__).resolve().parent


def scene_dir() -> str:
    if os.environ.get("TETCAST_SCENE_DIR"):
        return os.environ["TETCAST_SCENE_DIR"]
    for candidate in (_HERE / "scenes", _HERE.parents[1] / "configs" / "scenes"):
        if candidate.is_dir():
            return str(candidate)
    raise FileNotFoundError(f"no scene directory: neither {_HERE / 'scenes'} (installed with the package) nor "
                            f"configs/scenes beside it; set TETCAST_SCENE_DIR")
