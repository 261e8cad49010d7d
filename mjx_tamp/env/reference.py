"""A contact-rich push start without a planner, for environment tests and physics benchmarks.

`reference_instance(scene)` puts the closed gripper beside the object, on the side away from its goal,
pointing down, by damped-least-squares IK on the torso and arm with the base where the scene starts it.
It is no substitute for the TAMP `align` stream (no base placement, no collision checking): the object
must be within reach of the starting base. `push_actions` gives an open-loop action sequence that drives
the end-effector toward the goal, so the fingers meet the object within a few steps.
"""

from __future__ import annotations

import mujoco
import numpy as np

from models.robot import ARM_JOINTS, EE_SITE, FINGER_JOINTS, TORSO_JOINT
from models.scene import Scene
from mjx_tamp.env import task
from mjx_tamp.env.instance import PushInstance
from mjx_tamp.errors import SceneError

FINGER_OUTER_OFFSET_M = 0.016  # closed fingers: outer face of one finger from the ee site along y
STANDOFF_M = 0.01  # gap between finger and object at the start
EE_HEIGHT_ABOVE_TOP_M = 0.055  # ee above the table top: finger tips clear it by 7 mm, the palm the block by 5 mm


def reference_instance(scene: Scene, object_index: int = 0, iterations: int = 300) -> PushInstance:
    model = scene.model()
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("init").id)
    obj = scene.objects[object_index]
    p_obj = np.asarray(obj.p_world_init)
    push_dir = _push_direction(obj)
    p_target = p_obj - push_dir * (_support_m(obj, -push_dir) + FINGER_OUTER_OFFSET_M + STANDOFF_M)
    p_target[2] = scene.table.top_z + EE_HEIGHT_ABOVE_TOP_M
    z_axis = np.array([0.0, 0.0, -1.0])
    R_target = np.column_stack([np.cross(push_dir, z_axis), push_dir, z_axis])

    joints = [TORSO_JOINT, *ARM_JOINTS]
    jids = [model.joint(n).id for n in joints]
    qadr = model.jnt_qposadr[jids]
    dadr = model.jnt_dofadr[jids]
    low, high = model.jnt_range[jids, 0], model.jnt_range[jids, 1]
    for name in FINGER_JOINTS:
        data.qpos[model.jnt_qposadr[model.joint(name).id]] = 0.0
    site = model.site(EE_SITE).id
    jacp, jacr = np.zeros((3, model.nv)), np.zeros((3, model.nv))
    for _ in range(iterations):
        _kinematics(model, data)
        err = np.concatenate([p_target - data.site_xpos[site], _rotation_error(data.site_xmat[site].reshape(3, 3), R_target)])
        if np.linalg.norm(err) < 1e-5:
            break
        mujoco.mj_jacSite(model, data, jacp, jacr, site)
        J = np.vstack([jacp, jacr])[:, dadr]
        dq = J.T @ np.linalg.solve(J @ J.T + 1e-2 * np.eye(6), err)
        data.qpos[qadr] = np.clip(data.qpos[qadr] + np.clip(dq, -0.2, 0.2), low, high)
    mujoco.mj_kinematics(model, data)
    miss = np.linalg.norm(p_target - data.site_xpos[site])
    if miss > 5e-3:
        raise SceneError(f"object {obj.name} is out of reach of the starting base (ee misses by {miss:.3f} m)")
    mujoco.mj_forward(model, data)
    for contact in data.contact[: data.ncon]:
        if contact.dist < -1e-4:
            pair = (model.geom(contact.geom1).name, model.geom(contact.geom2).name)
            raise SceneError(f"reference push start penetrates {pair} by {-contact.dist:.4f} m")
    ctrl = data.ctrl.copy()
    for name in (TORSO_JOINT, *ARM_JOINTS, *FINGER_JOINTS):
        ctrl[model.actuator(name).id] = data.qpos[model.jnt_qposadr[model.joint(name).id]]
    return PushInstance(qpos=data.qpos.copy(), ctrl=ctrl, p_world_goal=np.asarray(obj.p_world_goal, dtype=float))


def push_actions(scene: Scene, instance: PushInstance, n_steps: int, speed_m_per_step: float = 0.004) -> np.ndarray:
    """(n_steps, 7) actions that move the ee horizontally toward the goal at `speed_m_per_step`.

    Planned kinematically on the arm targets (resolved-rate IK at each step), executed open loop.
    """
    model = scene.model()
    data = mujoco.MjData(model)
    data.qpos[:] = instance.qpos
    site = model.site(EE_SITE).id
    qadr = model.jnt_qposadr[[model.joint(n).id for n in ARM_JOINTS]]
    dadr = model.jnt_dofadr[[model.joint(n).id for n in ARM_JOINTS]]
    jacp, jacr = np.zeros((3, model.nv)), np.zeros((3, model.nv))
    _kinematics(model, data)
    direction = instance.p_world_goal - data.site_xpos[site]
    direction[2] = 0.0
    v = np.concatenate([speed_m_per_step * direction / np.linalg.norm(direction), np.zeros(3)])
    actions = np.zeros((n_steps, len(ARM_JOINTS)))
    for t in range(n_steps):
        _kinematics(model, data)
        mujoco.mj_jacSite(model, data, jacp, jacr, site)
        J = np.vstack([jacp, jacr])[:, dadr]
        dq = J.T @ np.linalg.solve(J @ J.T + 1e-4 * np.eye(6), v)
        actions[t] = np.clip(dq / task.MAX_DQ_RAD, -1.0, 1.0)
        data.qpos[qadr] += actions[t] * task.MAX_DQ_RAD
    return actions


def _kinematics(model: mujoco.MjModel, data: mujoco.MjData) -> None:
    """Frames and the quantities mj_jacSite needs."""
    mujoco.mj_kinematics(model, data)
    mujoco.mj_comPos(model, data)


def _support_m(obj, direction_xy: np.ndarray) -> float:
    """How far the block's footprint reaches from its centre along a horizontal direction [m]."""
    c, s = np.cos(obj.yaw_init), np.sin(obj.yaw_init)
    local = np.array([c * direction_xy[0] + s * direction_xy[1], -s * direction_xy[0] + c * direction_xy[1]])
    return float(0.5 * obj.size_m[0] * abs(local[0]) + 0.5 * obj.size_m[1] * abs(local[1]))


def _push_direction(obj) -> np.ndarray:
    d = np.asarray(obj.p_world_goal) - np.asarray(obj.p_world_init)
    d[2] = 0.0
    return d / np.linalg.norm(d)


def _rotation_error(R: np.ndarray, R_target: np.ndarray) -> np.ndarray:
    return 0.5 * sum(np.cross(R[:, k], R_target[:, k]) for k in range(3))
