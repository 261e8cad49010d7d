"""Velocities of the end-effector and the object from two consecutive push observations.

The observation layout is the dataset schema's (`schema.OBS_KEYS`: eef_pos, eef_quat, object_pos,
object_quat, all in the robot base frame). Velocities are displacements over one control period `dt`
[s]; the end-effector's equals the push environment's `velocity[:3]`, the object's are the mean over
the period rather than the simulator's velocity at its end. Works on any leading batch shape.
"""

from __future__ import annotations

import jax.numpy as jnp

from learners import schema

VELOCITY_DIM = 9  # v_base_ee (3) [m/s], v_base_obj (3) [m/s], w_base_obj (3) [rad/s]


def _slices() -> dict[str, slice]:
    out, start = {}, 0
    for key in schema.OBS_KEYS:
        out[key] = slice(start, start + schema.KEY_DIMS[key])
        start += schema.KEY_DIMS[key]
    return out


_SLICES = _slices()
OBS_DIM = sum(schema.KEY_DIMS[k] for k in schema.OBS_KEYS)


def quat_mul(a, b):
    """Hamilton product of (w, x, y, z) quaternions over the last axis."""
    aw, ax, ay, az = (a[..., i] for i in range(4))
    bw, bx, by, bz = (b[..., i] for i in range(4))
    return jnp.stack([
        aw * bw - ax * bx - ay * by - az * bz,
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
    ], axis=-1)


def angular_velocity(q_before, q_after, dt: float):
    """Angular velocity [rad/s] in the quaternions' frame taking q_before to q_after in dt [s].

    Uses the rotation q_after q_before^-1 (small-angle form, sign-fixed, so q and -q agree).
    """
    delta = quat_mul(q_after, q_before * jnp.asarray([1.0, -1.0, -1.0, -1.0]))
    sign = jnp.where(delta[..., :1] < 0, -1.0, 1.0)
    return 2.0 * sign * delta[..., 1:] / dt


def push_velocity(obs_before, obs_after, dt: float):
    """The 9-D velocity (see VELOCITY_DIM) between two observations dt [s] apart."""
    ee, obj, q_obj = _SLICES["eef_pos"], _SLICES["object_pos"], _SLICES["object_quat"]
    return jnp.concatenate([
        (obs_after[..., ee] - obs_before[..., ee]) / dt,
        (obs_after[..., obj] - obs_before[..., obj]) / dt,
        angular_velocity(obs_before[..., q_obj], obs_after[..., q_obj], dt),
    ], axis=-1)
