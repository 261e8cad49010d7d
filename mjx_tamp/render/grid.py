"""Tile equally sized frames into one image, row by row."""

from __future__ import annotations

import math

import numpy as np

GAP_PX = 4
BACKGROUND = 255  # white between tiles and in empty cells


def grid_columns(n: int) -> int:
    """Columns of the most nearly square grid for n tiles."""
    return max(1, math.ceil(math.sqrt(n)))


def tile(images: list[np.ndarray], columns: int, gap_px: int = GAP_PX) -> np.ndarray:
    """(rows * h + gaps, columns * w + gaps, 3) uint8 from n (h, w, 3) images; one image is returned as is."""
    if len(images) == 1:
        return images[0]
    h, w, c = images[0].shape
    rows = math.ceil(len(images) / columns)
    out = np.full((rows * h + (rows - 1) * gap_px, columns * w + (columns - 1) * gap_px, c), BACKGROUND, np.uint8)
    for k, image in enumerate(images):
        r, col = divmod(k, columns)
        y, x = r * (h + gap_px), col * (w + gap_px)
        out[y:y + h, x:x + w] = image
    return out
