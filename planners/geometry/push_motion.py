"""The scripted push (Watanabe et al.): joint-space interpolation from the pre-push configuration to
the configuration that would put the block at the goal if it were attached to the gripper; the
resulting joint targets are played open loop at the control rate."""

from __future__ import annotations

import numpy as np

CONTROL_HZ = 20.0
MAX_PUSH_STEPS = 200  # the paper's horizon


def push_step_count(distance_m: float, speed_mps: float, control_hz: float = CONTROL_HZ) -> int:
    """Control steps to push `distance_m` at `speed_mps` (at least 1, at most MAX_PUSH_STEPS)."""
    return int(np.clip(np.ceil(distance_m / speed_mps * control_hz), 1, MAX_PUSH_STEPS))


def attached_target(T_world_ee_start: np.ndarray, p_world_obj_start: np.ndarray, p_world_obj_goal: np.ndarray) -> np.ndarray:
    """T_world_ee that keeps the start ee-to-block offset with the block translated to its goal."""
    T = T_world_ee_start.copy()
    T[:3, 3] += np.asarray(p_world_obj_goal) - np.asarray(p_world_obj_start)
    return T


def joint_interpolation(q_start: np.ndarray, q_end: np.ndarray, n_steps: int) -> np.ndarray:
    """(n_steps + 1, n) joint targets from q_start to q_end, evenly spaced in time."""
    s = np.linspace(0.0, 1.0, n_steps + 1)[:, None]
    return q_start + (q_end - q_start) * s
