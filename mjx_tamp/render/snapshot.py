"""Scene snapshots: one offscreen frame of a MuJoCo state, written as PNG."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np

from mjx_tamp.render.frames import FrameRenderer


def render_frame(model: mujoco.MjModel, data: mujoco.MjData, camera: str = "overview",
                 height: int = 480, width: int = 640) -> np.ndarray:
    """(height, width, 3) uint8 image from a camera (see mjx_tamp.render.frames)."""
    with FrameRenderer(model, camera, height, width, shadows=True) as renderer:
        return renderer.render(data)


def write_png(image: np.ndarray, path: str | Path) -> Path:
    import matplotlib.image

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    matplotlib.image.imsave(path, image)
    return path
