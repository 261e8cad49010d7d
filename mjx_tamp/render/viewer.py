"""Play a trajectory in MuJoCo's interactive viewer (mujoco.viewer.launch_passive), on a display.

The motion loops at `speed` × real time until the window is closed; the camera is the viewer's own
(drag to orbit, right-drag to pan, scroll to zoom).
"""

from __future__ import annotations

import os
import sys
import time

import mujoco

from mjx_tamp.render.errors import NoDisplayError
from mjx_tamp.render.frames import add_markers
from mjx_tamp.render.trajectory import Trajectory, set_state

NO_DISPLAY_HINT = ("run it in a desktop session (or over `ssh -X`), or write a video instead with "
                   "--out FILE.mp4 (or .gif)")


def require_display() -> None:
    """Raise NoDisplayError unless a window can be opened here."""
    if sys.platform.startswith("linux") and not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        raise NoDisplayError("--viewer needs a display, and neither DISPLAY nor WAYLAND_DISPLAY is set: "
                             + NO_DISPLAY_HINT)


def play(model: mujoco.MjModel, trajectory: Trajectory, speed: float = 1.0) -> None:
    """Show `trajectory` in a viewer window, looping, until the window is closed."""
    require_display()
    import mujoco.viewer

    data = mujoco.MjData(model)
    set_state(model, data, trajectory.qpos[0])
    try:
        handle = mujoco.viewer.launch_passive(model, data)
    except Exception as err:  # no GLFW window (macOS needs `mjpython`), or a broken display
        raise NoDisplayError(f"the viewer could not open a window ({err}): {NO_DISPLAY_HINT}; "
                             "on macOS start it with `mjpython -m mjx_tamp.cli ...`") from err
    with handle as viewer:
        while viewer.is_running():
            for t, qpos in enumerate(trajectory.qpos):
                tic = time.perf_counter()
                with viewer.lock():
                    set_state(model, data, qpos)
                    viewer.user_scn.ngeom = 0
                    add_markers(viewer.user_scn, trajectory.markers(t))
                viewer.sync()
                if not viewer.is_running():
                    return
                time.sleep(max(0.0, trajectory.dt_s / speed - (time.perf_counter() - tic)))
