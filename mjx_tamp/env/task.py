"""The push task, defined once for both backends.

Every function takes the array namespace `xp` (numpy or jax.numpy) first, so MuJoCo C and MJX compute
observations, rewards and success with the same code.

- Control at 20 Hz (`CTRL_DT_S` = 0.05 s); each control step runs `ctrl_dt / model timestep` physics
  steps (0.005 s, so 10 substeps, with the shipped model).
- Action: 7 numbers in [-1, 1], one per arm joint; the arm's position targets move by
  `action * MAX_DQ_RAD` (0.025 rad per control step = 0.5 rad/s at full scale) and stay inside the joint
  ranges. Base, torso and fingers keep their targets.
- Observation (14): p_base_ee (3), q_base_ee (4), p_base_obj (3), q_base_obj (4). The base frame sits on
  the floor under the base centre, x forward, z up. Quaternions (w, x, y, z), each in the hemisphere
  of a reference orientation (q and -q are one rotation; a policy needs one of them, chosen smoothly):
  the object's is the identity (so w >= 0), the end-effector's is the gripper pointing down with its
  opening axis along the base's x (a forward push), where w is 0 and a w >= 0 rule would flip signs.
- Goal (3): p_base_goal, the object's target position.
- Velocity (9), for online RL: v_base_ee (3, from the last control step's displacement), v_base_obj (3),
  w_base_obj (3).
- Reward: dense, minus the object-to-goal distance [m]. Success: that distance < 0.05 m.
- Fallen: the object's centre is below the table top (it left the table).
"""

from __future__ import annotations

CTRL_DT_S = 0.05
MAX_DQ_RAD = 0.025
SUCCESS_RADIUS_M = 0.05
OBS_DIM = 14
GOAL_DIM = 3
ACTION_DIM = 7
VELOCITY_DIM = 9


def n_substeps(timestep_s: float) -> int:
    """Physics steps per control step."""
    n = round(CTRL_DT_S / timestep_s)
    if n < 1 or abs(n * timestep_s - CTRL_DT_S) > 1e-9:
        raise ValueError(f"model timestep {timestep_s} s does not divide the control period {CTRL_DT_S} s")
    return n


def quat_mul(xp, a, b):
    """Hamilton product of (w, x, y, z) quaternions."""
    aw, ax, ay, az = a[0], a[1], a[2], a[3]
    bw, bx, by, bz = b[0], b[1], b[2], b[3]
    return xp.stack([
        aw * bw - ax * bx - ay * by - az * bz,
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
    ])


def quat_rotate(xp, q, v):
    """Rotate vector v by unit quaternion q."""
    qv = xp.stack([0.0 * v[0], v[0], v[1], v[2]])
    q_conj = q * xp.asarray([1.0, -1.0, -1.0, -1.0])
    return quat_mul(xp, quat_mul(xp, q, qv), q_conj)[1:]


Q_REF_EE = (0.0, 0.7071067811865476, 0.7071067811865476, 0.0)  # gripper down, opening axis along base x
Q_REF_OBJ = (1.0, 0.0, 0.0, 0.0)


def canonical_quat(xp, q, q_ref=Q_REF_OBJ):
    """The same rotation as q, in the hemisphere of q_ref (dot(q, q_ref) >= 0)."""
    return xp.where(xp.dot(q, xp.asarray(q_ref)) < 0, -q, q)


def world_to_base_point(xp, base_pose, p_world):
    """Point in the base frame; base_pose = (x [m], y [m], yaw [rad]) of the base on the floor."""
    c, s = xp.cos(base_pose[2]), xp.sin(base_pose[2])
    dx, dy = p_world[0] - base_pose[0], p_world[1] - base_pose[1]
    return xp.stack([c * dx + s * dy, -s * dx + c * dy, p_world[2]])


def world_to_base_vector(xp, base_pose, v_world):
    c, s = xp.cos(base_pose[2]), xp.sin(base_pose[2])
    return xp.stack([c * v_world[0] + s * v_world[1], -s * v_world[0] + c * v_world[1], v_world[2]])


def world_to_base_quat(xp, base_pose, q_world, q_ref=Q_REF_OBJ):
    half = 0.5 * base_pose[2]
    q_world_base_inv = xp.stack([xp.cos(half), 0.0 * half, 0.0 * half, -xp.sin(half)])
    return canonical_quat(xp, quat_mul(xp, q_world_base_inv, q_world), q_ref)


def observation(xp, base_pose, p_world_ee, q_world_ee, p_world_obj, q_world_obj):
    """The 14-D observation in the robot base frame."""
    return xp.concatenate([
        world_to_base_point(xp, base_pose, p_world_ee),
        world_to_base_quat(xp, base_pose, q_world_ee, Q_REF_EE),
        world_to_base_point(xp, base_pose, p_world_obj),
        world_to_base_quat(xp, base_pose, q_world_obj),
    ])


def velocity(xp, base_pose, p_base_ee_before, p_base_ee_after, v_world_obj, w_local_obj, q_world_obj):
    """The 9-D velocity record (see module docstring). Free-joint angular velocity is body-local."""
    v_base_ee = (p_base_ee_after - p_base_ee_before) / CTRL_DT_S
    w_world_obj = quat_rotate(xp, q_world_obj, w_local_obj)
    return xp.concatenate([
        v_base_ee,
        world_to_base_vector(xp, base_pose, v_world_obj),
        world_to_base_vector(xp, base_pose, w_world_obj),
    ])


def object_goal_distance(xp, obs, goal):
    return xp.linalg.norm(obs[..., 7:10] - goal, axis=-1)


def dense_reward(xp, obs, goal):
    """Minus the object-to-goal distance [m]."""
    return -object_goal_distance(xp, obs, goal)


def sparse_reward(xp, obs, goal):
    """0 on success, -1 otherwise (the HER convention)."""
    return xp.where(object_goal_distance(xp, obs, goal) < SUCCESS_RADIUS_M, 0.0, -1.0)


def is_success(xp, obs, goal):
    return object_goal_distance(xp, obs, goal) < SUCCESS_RADIUS_M


def arm_targets(xp, ctrl_arm, action, ctrl_low, ctrl_high):
    """New arm position targets [rad] from the previous targets and a [-1, 1] action."""
    return xp.clip(ctrl_arm + xp.clip(action, -1.0, 1.0) * MAX_DQ_RAD, ctrl_low, ctrl_high)
