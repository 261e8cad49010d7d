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


def quat_of(R: np.ndarray) -> np.ndarray:
    quat = np.empty(4)
    mujoco.mju_mat2Quat(quat, np.ascontiguousarray(R, dtype=float).ravel())
    return quat


def _face_up(axis: int, sign: float) -> np.ndarray:
    """The quarter-turn rotation taking body axis `sign` * e_axis to world z (about a horizontal axis)."""
    v = sign * np.eye(3)[axis]
    if axis == 2:
        return np.eye(3) if sign > 0 else np.diag([1.0, -1.0, -1.0])
    k = np.cross(v, (0.0, 0.0, 1.0))
    K = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.rint(np.eye(3) + K + K @ K)  # Rodrigues' formula at a right angle


FACES_UP = {(axis, sign): _face_up(axis, sign) for axis in range(3) for sign in (1.0, -1.0)}


def resting_frame(R_world_obj: np.ndarray) -> tuple[np.ndarray, float, float]:
    """Split a box's orientation into the face it rests on and a heading: R_world_obj ≈ rot_z(yaw) @ R_rest,
    R_rest the quarter-turn rotation (FACES_UP) that takes the body axis nearest world up to z.
    Returns (R_rest, yaw [rad], tilt [rad] of that axis from world up)."""
    up = R_world_obj[2]  # the world z components of the body axes
    axis = int(np.argmax(np.abs(up)))
    R_rest = FACES_UP[(axis, float(np.sign(up[axis])))]
    return R_rest, yaw_of(R_world_obj @ R_rest.T), float(np.arccos(np.clip(abs(up[axis]), 0.0, 1.0)))


def wrap_angle(a: float) -> float:
    """Angle in [-pi, pi) [rad]."""
    return float((a + np.pi) % (2 * np.pi) - np.pi)


def rotation_angle(R_a: np.ndarray, R_b: np.ndarray) -> float:
    """Angle [rad] of the rotation taking R_a to R_b."""
    c = 0.5 * (np.trace(R_a.T @ R_b) - 1.0)
    return float(np.arccos(np.clip(c, -1.0, 1.0)))
