"""Push-problem instances: the state the push starts from and the goal it must reach."""

from __future__ import annotations

import mujoco
import numpy as np
from flax import struct

from models.scene import Scene


@struct.dataclass
class PushInstance:
    """A push start state and goal (a pytree). Arrays may carry leading batch dimensions (MJX vmaps over them)."""

    qpos: np.ndarray  # (nq,) full MuJoCo qpos after `align`
    ctrl: np.ndarray  # (nu,) servo targets holding that state
    p_world_goal: np.ndarray  # (3,) [m]


def home_instance(scene: Scene, object_index: int = 0) -> PushInstance:
    """The scene's initial state (robot at its start, arm at home) with the object's sampled goal.

    Instances after a real `align` come from the TAMP solver; this one needs no planner and serves tests
    and benchmarks of the environment itself.
    """
    model = scene.model()
    key = model.key("init")
    return PushInstance(
        qpos=key.qpos.copy(),
        ctrl=key.ctrl.copy(),
        p_world_goal=np.asarray(scene.objects[object_index].p_world_goal, dtype=float),
    )


def stack_instances(instances) -> PushInstance:
    """Stack instances along a new leading axis (for vmapped rollouts)."""
    return PushInstance(
        qpos=np.stack([i.qpos for i in instances]),
        ctrl=np.stack([i.ctrl for i in instances]),
        p_world_goal=np.stack([i.p_world_goal for i in instances]),
    )


def data_at(model: mujoco.MjModel, instance: PushInstance) -> mujoco.MjData:
    """A fresh MjData set to the instance, with derived quantities computed."""
    data = mujoco.MjData(model)
    data.qpos[:] = instance.qpos
    data.ctrl[:] = instance.ctrl
    mujoco.mj_forward(model, data)
    return data
