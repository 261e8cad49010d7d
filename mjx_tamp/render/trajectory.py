"""A recorded motion (qpos per control step) and its replay on MuJoCo C into frames.

Positions alone fix what a frame shows, so a motion computed anywhere (the MuJoCo executor, a batch of
MJX episodes) is replayed by setting qpos and running the position stage of the forward dynamics.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import mujoco
import numpy as np
from tqdm.auto import tqdm

from mjx_tamp.env.task import SUCCESS_RADIUS_M
from mjx_tamp.render.frames import FrameRenderer, Marker
from mjx_tamp.render.grid import grid_columns, tile

AT_GOAL_RGBA = (0.1, 0.6, 1.0, 0.8)  # goal disk while the object is within the success radius (blue)
AWAY_RGBA = (1.0, 0.5, 0.0, 0.8)  # otherwise (orange); both stand out on the green goal region


@dataclass(frozen=True)
class Trajectory:
    """qpos (T, nq) every dt_s [s]; for a push, where its goal disk lies and when the object is at the goal."""

    qpos: np.ndarray
    dt_s: float
    p_world_goal_marker: np.ndarray | None = None  # (3,) centre of the goal disk on the table [m]
    at_goal: np.ndarray | None = None  # (T,) bool: the object within the success radius

    def __len__(self) -> int:
        return len(self.qpos)

    @property
    def duration_s(self) -> float:
        return (len(self) - 1) * self.dt_s

    def final(self) -> "Trajectory":
        """The last state alone."""
        at_goal = None if self.at_goal is None else self.at_goal[-1:]
        return dataclasses.replace(self, qpos=self.qpos[-1:], at_goal=at_goal)

    def markers(self, t: int) -> tuple[Marker, ...]:
        """The goal disk at step t (blue while the object is there, else orange), or none."""
        if self.p_world_goal_marker is None:
            return ()
        rgba = AT_GOAL_RGBA if self.at_goal is not None and self.at_goal[t] else AWAY_RGBA
        return (Marker(self.p_world_goal_marker, SUCCESS_RADIUS_M, rgba),)


def set_state(model: mujoco.MjModel, data: mujoco.MjData, qpos: np.ndarray) -> None:
    """Put `data` at `qpos` with everything a frame shows computed (frames, cameras, lights)."""
    data.qpos[:] = qpos
    mujoco.mj_fwdPosition(model, data)


def frame_stride(dt_s: float, fps: float, speed: float = 1.0) -> int:
    """Control steps per video frame so that `fps` frames per second play at `speed` × real time."""
    return max(1, round(speed / (fps * dt_s)))


def frame_steps(length: int, stride: int) -> list[int]:
    """Steps shown: every `stride`-th one, and always the last."""
    steps = list(range(0, length, stride))
    return steps if steps[-1] == length - 1 else [*steps, length - 1]


def replay(model: mujoco.MjModel, trajectories: list[Trajectory], renderer: FrameRenderer, stride: int = 1,
           progress: bool = True) -> list[np.ndarray]:
    """Frames of the trajectories side by side (a grid when several), every `stride` control steps.

    Shorter trajectories hold their last state until the longest ends."""
    data = mujoco.MjData(model)
    columns = grid_columns(len(trajectories))
    frames = []
    for t in tqdm(frame_steps(max(map(len, trajectories)), stride), unit="frame", desc="render", disable=not progress):
        tiles = []
        for trajectory in trajectories:
            k = min(t, len(trajectory) - 1)
            set_state(model, data, trajectory.qpos[k])
            tiles.append(renderer.render(data, trajectory.markers(k)))
        frames.append(tile(tiles, columns))
    return frames
