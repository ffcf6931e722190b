"""Image error of a rendering against a reference, from the float32 RGBA arrays ``tetcast render
--npy`` writes (colour already composited over the scene's background, alpha kept).

The definitions are those of the C++ correctness tests (cpp/src/render/frame/image_compare.cpp), so that
the accuracy table and the stability table measure the same thing:
  rmse        over the three colour channels of every pixel, in [0, 1]
  max_error   the largest channel difference
  psnr        20 log10(1 / rmse) dB; infinite for identical images
  share_over_1, share_over_2   share of pixels with some channel off by more than 1/255 (2/255)
  covered     pixels whose reference opacity is above 0.01
  lost        covered pixels whose opacity in the test image is below a tenth of the reference's
"""

from __future__ import annotations

import math
import os
from dataclasses import asdict, dataclass

import numpy as np

COVERED_ALPHA = 0.01
LOST_FRACTION = 0.1


class ImageShapeError(ValueError):
    """The two images cannot be compared (not H x W x 4, or different sizes)."""


@dataclass(frozen=True)
class ImageError:
    rmse: float
    max_error: float
    psnr: float
    share_over_1: float
    share_over_2: float
    pixels: int
    covered: int
    lost: int

    def as_dict(self) -> dict[str, float | int]:
        return asdict(self)


def load_rgba(path: str | os.PathLike[str]) -> np.ndarray:
    """An H x W x 4 float array from a .npy file; ImageShapeError naming the file otherwise."""
    a = np.load(path, allow_pickle=False)
    if a.ndim != 3 or a.shape[2] != 4:
        raise ImageShapeError(f"{path}: expected an H x W x 4 RGBA array, found shape {a.shape}")
    return a


def compare(test: np.ndarray, reference: np.ndarray) -> ImageError:
    if test.shape != reference.shape or test.ndim != 3 or test.shape[2] != 4:
        raise ImageShapeError(f"cannot compare images of shapes {test.shape} and {reference.shape}")
    t = test.astype(np.float64)
    r = reference.astype(np.float64)
    diff = np.abs(t[..., :3] - r[..., :3])
    worst = diff.max(axis=2)
    pixels = int(worst.size)
    rmse = float(np.sqrt(np.mean(diff * diff))) if pixels else 0.0
    covered = r[..., 3] > COVERED_ALPHA
    lost = covered & (t[..., 3] < LOST_FRACTION * r[..., 3])
    return ImageError(
        rmse=rmse,
        max_error=float(worst.max()) if pixels else 0.0,
        psnr=20 * math.log10(1 / rmse) if rmse > 0 else math.inf,
        share_over_1=float(np.count_nonzero(worst > 1 / 255)) / max(pixels, 1),
        share_over_2=float(np.count_nonzero(worst > 2 / 255)) / max(pixels, 1),
        pixels=pixels,
        covered=int(np.count_nonzero(covered)),
        lost=int(np.count_nonzero(lost)),
    )


def compare_files(test: str | os.PathLike[str], reference: str | os.PathLike[str]) -> ImageError:
    return compare(load_rgba(test), load_rgba(reference))
