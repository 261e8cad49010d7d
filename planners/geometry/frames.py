"""Rigid transforms as 4x4 numpy arrays (T_a_b maps points in frame b to frame a); quaternions (w, x, y, z)."""

from __future__ import annotations

import mujoco
import numpy as np


def make_T(p: np.ndarray, R: np.ndarray | None = None) -> np.ndarray:
    T = np.eye(4)
    T[:3, 3] = p
    if R is not None:
        T[:3, :3] = R
    return T


def rot_z(yaw: float) -> np.ndarray:
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def R_from_quat(quat: np.ndarray) -> np.ndarray:
    R = np.empty(9)
    mujoco.mju_quat2Mat(R, np.asarray(quat, dtype=float))
    return R.reshape(3, 3)


def yaw_of(R: np.ndarray) -> float:
    """The heading [rad] of a frame's x axis about the world z axis."""
    return float(np.arctan2(R[1, 0], R[0, 0]))


def yaw_quat(yaw: float) -> np.ndarray:
    return np.array([np.cos(0.5 * yaw), 0.0, 0.0, np.sin(0.5 * yaw)])


def wrap_angle(a: float) -> float:
    """Angle in [-pi, pi) [rad]."""
    return float((a + np.pi) % (2 * np.pi) - np.pi)


def rotation_angle(R_a: np.ndarray, R_b: np.ndarray) -> float:
    """Angle [rad] of the rotation taking R_a to R_b."""
    c = 0.5 * (np.trace(R_a.T @ R_b) - 1.0)
    return float(np.arccos(np.clip(c, -1.0, 1.0)))
