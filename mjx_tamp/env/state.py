"""What the push environment reports after reset and after each control step (both backends)."""

from __future__ import annotations

from flax import struct

from mjx_tamp.env import task
from mjx_tamp.env.layout import PushLayout


# [m/s or rad/s] a |qvel| entry above this is a diverged simulation, not motion: 10x the largest speed
# seen under uniform random arm actions from TAMP push starts (10.2 rad/s, a spinning block). MJX can
# blow up without NaNs: in online training one block ended hundreds of km away within an episode.
MAX_SPEED = 100.0


def physics_ok(xp, qpos, qvel):
    """Whether a physics state is finite and its speeds are bounded (MAX_SPEED)."""
    return xp.all(xp.isfinite(qpos)) & xp.all(xp.isfinite(qvel)) & xp.all(xp.abs(qvel) <= MAX_SPEED)


@struct.dataclass
class TaskState:
    obs: object  # (14,) see mjx_tamp.env.task
    goal: object  # (3,) p_base_goal [m]
    velocity: object  # (9,)
    reward: object  # () dense reward
    success: object  # () bool: object within 5 cm of the goal
    fallen: object  # () bool: object left the table; the env's state stops changing (no floor for blocks)
    failed: object  # () bool: non-finite action (MJX) or a diverged simulation; the state stops changing
    t: object  # () control steps since reset


def task_state(xp, layout: PushLayout, qpos, qvel, site_xpos, xquat, p_world_goal, p_base_ee_before, t, failed):
    """Compute the task quantities from raw MuJoCo arrays (MjData or mjx.Data fields)."""
    base_pose = qpos[layout.qpos_base]
    o, v = layout.qpos_obj, layout.qvel_obj
    q_world_obj = qpos[o + 3:o + 7] / xp.linalg.norm(qpos[o + 3:o + 7])
    q_world_ee = task.quat_mul(xp, xquat[layout.ee_body], xp.asarray(layout.q_body_ee))
    obs = task.observation(xp, base_pose, site_xpos[layout.ee_site], q_world_ee, qpos[o:o + 3], q_world_obj)
    goal = task.world_to_base_point(xp, base_pose, p_world_goal)
    if p_base_ee_before is None:
        p_base_ee_before = obs[:3]
    return TaskState(
        obs=obs,
        goal=goal,
        velocity=task.velocity(xp, base_pose, p_base_ee_before, obs[:3], qvel[v:v + 3], qvel[v + 3:v + 6], q_world_obj),
        reward=task.dense_reward(xp, obs, goal),
        success=task.is_success(xp, obs, goal),
        fallen=qpos[o + 2] < layout.table_top_z,
        failed=failed,
        t=t,
    )
