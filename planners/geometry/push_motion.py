"""The scripted push (Watanabe et al.): joint-space interpolation from the pre-push configuration to
the configuration that would put the block at the goal if it were attached to the gripper; the
resulting joint targets are played open loop at the control rate."""

from __future__ import annotations

import numpy as np

CONTROL_HZ = 20.0
MAX_PUSH_STEPS = 200  # the paper's horizon
MAX_DQ_RAD = 0.025  # largest arm joint change per control step: the push env's action scale


def push_step_count(distance_m: float, dq_rad: np.ndarray, speed_mps: float, control_hz: float = CONTROL_HZ) -> int:
    """Control steps to push `distance_m` at `speed_mps` with no joint moving more than MAX_DQ_RAD
    per step for the joint change `dq_rad` (at least 1; may exceed MAX_PUSH_STEPS)."""
    by_speed = distance_m / speed_mps * control_hz
    by_joints = float(np.max(np.abs(dq_rad))) / MAX_DQ_RAD
    return max(1, int(np.ceil(max(by_speed, by_joints))))


def attached_target(T_world_ee_start: np.ndarray, p_world_obj_start: np.ndarray, p_world_obj_goal: np.ndarray) -> np.ndarray:
    """T_world_ee that keeps the start ee-to-block offset with the block translated to its goal."""
    T = T_world_ee_start.copy()
    T[:3, 3] += np.asarray(p_world_obj_goal) - np.asarray(p_world_obj_start)
    return T


def joint_interpolation(q_start: np.ndarray, q_end: np.ndarray, n_steps: int) -> np.ndarray:
    """(n_steps + 1, n) joint targets from q_start to q_end, evenly spaced in time."""
    s = np.linspace(0.0, 1.0, n_steps + 1)[:, None]
    return q_start + (q_end - q_start) * s
