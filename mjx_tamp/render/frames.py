"""Offscreen frames of MuJoCo states: one renderer reused over many frames, a camera, goal markers.

Cameras are the model's named ones (`overview`, `head_camera`) or free ones aimed at the table:
`top` (close and steep: blocks and goals stay in view wherever the robot stands) and `wide` (the
table and the floor around it, where the robot drives). A goal marker is a flat disk of the
push success radius, drawn into the frame only (it is no part of the model). Shadows cost about 10x
the frame time on OSMesa (software GL), so by default they are drawn on other GL backends only.
"""

from __future__ import annotations

import os
import sys
from dataclasses import dataclass

import mujoco
import numpy as np

from mjx_tamp.errors import MjxTampError
from mjx_tamp.gl import INSTALL_HINT

VISIBLE_GROUPS = (1, 2)  # robot links and visual geoms; collision-only geoms (group 3) stay hidden
# free cameras aimed at the table top's centre: (distance [m], elevation [deg], azimuth [deg])
FREE_CAMERAS = {
    "top": (1.8, -65.0, 0.0),  # close and steep, looking along world +x from the robot's start side
    "wide": (3.6, -40.0, 35.0),  # the table and the floor around it, where the robot drives
}
MARKER_HALF_HEIGHT_M = 0.001
MARKER_LIFT_M = 0.0025  # above the table top, clear of the goal plate (1 mm thick)


@dataclass(frozen=True)
class Marker:
    """A disk lying on the table top at p_world [m] (its xy; z the top), radius [m], colour rgba in [0, 1]."""

    p_world: np.ndarray
    radius_m: float
    rgba: tuple[float, float, float, float]


class FrameRenderer:
    """`render(data, markers) -> (height, width, 3) uint8`; close() (or `with`) frees the GL context.

    Enlarges the model's offscreen buffer when the frame is larger than it."""

    def __init__(self, model: mujoco.MjModel, camera: str = "overview", height: int = 480, width: int = 640,
                 shadows: bool | None = None):
        cameras = [model.camera(i).name for i in range(model.ncam)]
        if camera not in FREE_CAMERAS and camera not in cameras:
            raise MjxTampError(f"unknown camera {camera!r}: choose one of {[*cameras, *FREE_CAMERAS]}")
        # the offscreen buffer must hold the frame (models default to 640x480)
        model.vis.global_.offwidth = max(model.vis.global_.offwidth, width)
        model.vis.global_.offheight = max(model.vis.global_.offheight, height)
        _check_gl_backend()
        try:
            self.renderer = mujoco.Renderer(model, height, width)
        except Exception as err:  # the GL backend could not start: say how to get one
            raise MjxTampError(f"cannot start the offscreen renderer ({err}); {INSTALL_HINT}") from err
        if shadows is None:
            shadows = os.environ.get("MUJOCO_GL") != "osmesa"
        self.renderer.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = shadows
        self.option = mujoco.MjvOption()
        self.option.geomgroup[:] = 0
        for group in VISIBLE_GROUPS:
            self.option.geomgroup[group] = 1
        self.camera: str | mujoco.MjvCamera = camera
        if camera in FREE_CAMERAS:
            self.camera = _table_camera(model, *FREE_CAMERAS[camera])

    def render(self, data: mujoco.MjData, markers: tuple[Marker, ...] = ()) -> np.ndarray:
        self.renderer.update_scene(data, camera=self.camera, scene_option=self.option)
        add_markers(self.renderer.scene, markers)
        return self.renderer.render().copy()

    def close(self) -> None:
        self.renderer.close()

    def __enter__(self) -> "FrameRenderer":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def _check_gl_backend() -> None:
    """A headless GL backend is in use: MuJoCo fixes it at import, so one chosen later (mjx_tamp.gl) is
    not; with none and no X display on Linux, MuJoCo would try GLFW windows (which can abort the process)."""
    wanted = os.environ.get("MUJOCO_GL")
    if wanted is None and sys.platform.startswith("linux") and not os.environ.get("DISPLAY"):
        raise MjxTampError(f"cannot start the offscreen renderer: {INSTALL_HINT}")
    gl_context = getattr(mujoco, "GLContext", None)
    if gl_context is None:  # MUJOCO_GL=disable: mujoco was imported without any GL backend
        raise MjxTampError(f"cannot start the offscreen renderer: mujoco was imported with rendering off "
                           f"(MUJOCO_GL={wanted!r}); set MUJOCO_GL to egl or osmesa, or leave it unset")
    used = gl_context.__module__.rsplit(".", 1)[-1]
    if wanted in ("egl", "osmesa") and used != wanted:
        raise MjxTampError(f"mujoco was imported before mjx_tamp chose the headless GL backend {wanted!r}, so "
                           f"it uses {used!r}: import mjx_tamp before mujoco, or set MUJOCO_GL={wanted} beforehand")


def add_markers(scene: mujoco.MjvScene, markers: tuple[Marker, ...]) -> None:
    """Append the markers' disks to a visual scene (as many as it has room for)."""
    for marker in markers:
        if scene.ngeom >= scene.maxgeom:
            return
        p = np.asarray(marker.p_world, float) + np.array([0.0, 0.0, MARKER_LIFT_M])
        mujoco.mjv_initGeom(scene.geoms[scene.ngeom], mujoco.mjtGeom.mjGEOM_CYLINDER,
                            np.array([marker.radius_m, MARKER_HALF_HEIGHT_M, 0.0]), p, np.eye(3).ravel(),
                            np.asarray(marker.rgba, np.float32))
        scene.ngeom += 1


def _table_camera(model: mujoco.MjModel, distance_m: float, elevation_deg: float,
                  azimuth_deg: float) -> mujoco.MjvCamera:
    """A free camera looking at the table top's centre."""
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    table = model.geom("table_collision").id
    camera = mujoco.MjvCamera()
    camera.type = mujoco.mjtCamera.mjCAMERA_FREE
    camera.lookat[:] = data.geom_xpos[table] + np.array([0.0, 0.0, model.geom_size[table, 2]])
    camera.distance, camera.elevation, camera.azimuth = distance_m, elevation_deg, azimuth_deg
    return camera
