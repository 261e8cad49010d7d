"""Scene snapshots: one offscreen frame of a MuJoCo state, written as PNG."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np

from mjx_tamp.errors import MjxTampError
from mjx_tamp.gl import INSTALL_HINT

VISIBLE_GROUPS = (1, 2)  # robot links and visual geoms; collision-only geoms (group 3) stay hidden


def render_frame(model: mujoco.MjModel, data: mujoco.MjData, camera: str = "overview",
                 height: int = 480, width: int = 640) -> np.ndarray:
    """(height, width, 3) uint8 image from a named camera."""
    try:
        renderer = mujoco.Renderer(model, height, width)
    except Exception as err:  # the GL backend could not start: say how to get one
        raise MjxTampError(f"cannot start the offscreen renderer ({err}); {INSTALL_HINT}") from err
    try:
        option = mujoco.MjvOption()
        option.geomgroup[:] = 0
        for group in VISIBLE_GROUPS:
            option.geomgroup[group] = 1
        renderer.update_scene(data, camera=camera, scene_option=option)
        return renderer.render().copy()
    finally:
        renderer.close()


def write_png(image: np.ndarray, path: str | Path) -> Path:
    import matplotlib.image

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    matplotlib.image.imsave(path, image)
    return path
