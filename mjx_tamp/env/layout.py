"""Indices into MuJoCo arrays for the push task, looked up once per model."""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from models.robot import ARM_JOINTS, BASE_JOINTS, EE_SITE
from mjx_tamp.errors import SceneError


@dataclass(frozen=True)
class PushLayout:
    """Where the push task's quantities live in qpos / qvel / ctrl / xpos of one model."""

    qpos_base: np.ndarray  # (3,) x, y, yaw
    qpos_arm: np.ndarray  # (7,)
    ctrl_arm: np.ndarray  # (7,) actuator ids of the arm servos
    ctrl_arm_low: np.ndarray  # (7,) [rad]
    ctrl_arm_high: np.ndarray  # (7,) [rad]
    qpos_obj: int  # start of the pushed object's free joint in qpos (pos 3, quat 4)
    qvel_obj: int  # start in qvel (linear world 3, angular local 3)
    ee_site: int
    ee_body: int
    q_body_ee: np.ndarray  # (4,) site orientation in its body
    table_top_z: float
    n_substeps: int

    @classmethod
    def from_model(cls, model: mujoco.MjModel, object_name: str, table_top_z: float) -> "PushLayout":
        from mjx_tamp.env.task import n_substeps

        def joint(name):
            jid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name)
            if jid < 0:
                raise SceneError(f"model has no joint '{name}': build it with models.build_scene")
            return jid

        arm = [joint(n) for n in ARM_JOINTS]
        act = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, n) for n in ARM_JOINTS]
        obj = joint(f"{object_name}_joint")
        site = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, EE_SITE)
        return cls(
            qpos_base=np.array([model.jnt_qposadr[joint(n)] for n in BASE_JOINTS]),
            qpos_arm=np.array([model.jnt_qposadr[j] for j in arm]),
            ctrl_arm=np.array(act),
            ctrl_arm_low=model.actuator_ctrlrange[act, 0].copy(),
            ctrl_arm_high=model.actuator_ctrlrange[act, 1].copy(),
            qpos_obj=int(model.jnt_qposadr[obj]),
            qvel_obj=int(model.jnt_dofadr[obj]),
            ee_site=site,
            ee_body=int(model.site_bodyid[site]),
            q_body_ee=model.site_quat[site].copy(),
            table_top_z=float(table_top_z),
            n_substeps=n_substeps(model.opt.timestep),
        )
