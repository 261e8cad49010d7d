"""Samplers for block tasks: placements on a rectangle, top grasps, and push alignments.

Frames: world z is up; a block's frame here is its resting frame, at its centre with z up (the body
frame of a block standing upright; `resting_size` gives the extents of one resting on another face);
the gripper frame ("ee") has z pointing out of the fingers (approach) and y along the finger opening.
"""

from __future__ import annotations

import numpy as np

from planners.geometry.frames import make_T, rot_z

R_EE_DOWN = np.diag([1.0, -1.0, -1.0])  # gripper pointing down, ee x along world x


def resting_size(size_m, R_rest: np.ndarray) -> np.ndarray:
    """Extents [m] along the resting frame's axes of a box of body extents `size_m` resting on the face
    that the quarter-turn rotation `R_rest` (body to resting frame) turns down."""
    return np.abs(R_rest) @ np.asarray(size_m, float)


def footprint_half_extent(size_m, yaw: float) -> np.ndarray:
    """Half extents [m] along world x and y of a block footprint turned by `yaw` [rad]."""
    hx, hy = 0.5 * size_m[0], 0.5 * size_m[1]
    c, s = abs(np.cos(yaw)), abs(np.sin(yaw))
    return np.array([hx * c + hy * s, hx * s + hy * c])


def extent_along(size_m, yaw: float, direction_xy: np.ndarray) -> float:
    """Half extent [m] of a block footprint along a unit direction."""
    local = rot_z(-yaw)[:2, :2] @ direction_xy
    return float(0.5 * size_m[0] * abs(local[0]) + 0.5 * size_m[1] * abs(local[1]))


def sample_placement(
    rng: np.random.Generator,
    size_m,
    area_center_xy,
    area_size_xy,
    support_z: float,
    yaw: float | None = None,
    margin_m: float = 0.0,
) -> tuple[np.ndarray, float] | None:
    """A block centre [m] and yaw [rad] with the footprint inside the area (shrunk by `margin_m`);
    yaw uniform when not given; None when the block does not fit."""
    yaw = float(rng.uniform(-np.pi, np.pi)) if yaw is None else yaw
    half = 0.5 * np.asarray(area_size_xy) - footprint_half_extent(size_m, yaw) - margin_m
    if np.any(half < 0):
        return None
    xy = np.asarray(area_center_xy) + rng.uniform(-half, half)
    return np.array([xy[0], xy[1], support_z + 0.5 * size_m[2]]), yaw


def top_grasps(size_m, depth_m: float, max_width_m: float) -> list[np.ndarray]:
    """T_obj_ee of the top grasps: gripper pointing down, fingers closing on a pair of side faces,
    the ee `depth_m` below the top face. Only faces no wider than `max_width_m`."""
    grasps = []
    for k in range(4):
        yaw = 0.5 * np.pi * k
        width = size_m[1] if k % 2 == 0 else size_m[0]  # the opening axis (ee y) spans this side
        if width > max_width_m:
            continue
        p = np.array([0.0, 0.0, 0.5 * size_m[2] - depth_m])
        grasps.append(make_T(p, rot_z(yaw) @ R_EE_DOWN))
    return grasps


def push_alignment(
    p_world_obj: np.ndarray,
    yaw_obj: float,
    p_world_goal: np.ndarray,
    size_m,
    approach_world: np.ndarray,
    contact_offset_m: float,
    ee_height_m: float,
    support_z: float,
    approach_shift_m: float = 0.0,
    flip: bool = False,
) -> np.ndarray:
    """T_world_ee behind the block for a push towards `p_world_goal`: ee x along the push direction
    (against it when `flip`), so the finger plane (ee y-z) is orthogonal to it; ee z along
    `approach_world` (a unit vector orthogonal to the push: straight down, or horizontal for a side
    push); the ee origin `contact_offset_m` behind the block's back face, `ee_height_m` above the
    support surface, then moved `approach_shift_m` along the approach axis."""
    d = push_direction(p_world_obj, p_world_goal)
    x_axis = np.array([d[0], d[1], 0.0]) * (-1.0 if flip else 1.0)
    z_axis = np.asarray(approach_world, float)
    p = np.empty(3)
    p[:2] = p_world_obj[:2] - d * (extent_along(size_m, yaw_obj, d) + contact_offset_m)
    p[2] = support_z + ee_height_m
    p += approach_shift_m * z_axis
    return make_T(p, np.column_stack([x_axis, np.cross(z_axis, x_axis), z_axis]))


def push_direction(p_world_obj: np.ndarray, p_world_goal: np.ndarray) -> np.ndarray:
    """Unit push direction in the plane."""
    d = np.asarray(p_world_goal[:2] - p_world_obj[:2], float)
    return d / np.linalg.norm(d)


def push_approaches(direction_xy: np.ndarray) -> list[np.ndarray]:
    """Approach axes orthogonal to a push: down, and horizontal to either side."""
    side = np.array([-direction_xy[1], direction_xy[0], 0.0])
    return [np.array([0.0, 0.0, -1.0]), side, -side]
