"""The push environment on MuJoCo C: one env, for planning, collection and CPU users.

As on MJX, an env whose object has left the table (`fallen`) freezes: later steps leave its state
unchanged. A diverged simulation (non-finite, MAX_SPEED exceeded or MuJoCo's bad-acceleration warning)
is reported `failed`, and stepping on from it is refused.
"""

from __future__ import annotations

import mujoco
import numpy as np

from models.scene import Scene
from mjx_tamp.env import task
from mjx_tamp.env.instance import PushInstance
from mjx_tamp.env.layout import PushLayout
from mjx_tamp.env.state import TaskState, physics_ok, task_state
from mjx_tamp.errors import ActionError, MjxTampError


class PushEnv:
    """`reset(instance) -> TaskState`, `step(action) -> TaskState`; the MjData lives in `self.data`."""

    def __init__(self, scene: Scene, object_index: int = 0):
        self.scene = scene
        self.model = scene.model()
        self.layout = PushLayout.from_model(self.model, scene.objects[object_index].name, scene.table.top_z)
        self.data = mujoco.MjData(self.model)
        self._goal = np.zeros(3)
        self.state: TaskState | None = None

    def reset(self, instance: PushInstance) -> TaskState:
        mujoco.mj_resetData(self.model, self.data)
        self.data.qpos[:] = instance.qpos
        self.data.ctrl[:] = instance.ctrl
        mujoco.mj_forward(self.model, self.data)
        self._goal = np.asarray(instance.p_world_goal, dtype=float)
        self.state = self._read(None, 0, False)
        return self.state

    def step(self, action) -> TaskState:
        if self.state is None:
            raise MjxTampError("step() before reset(): call reset(instance) first")
        if self.state.failed:
            raise MjxTampError("the physics diverged at the previous step: reset the environment")
        action = np.asarray(action, dtype=float)
        if action.shape != (task.ACTION_DIM,):
            raise ActionError(f"action must have shape ({task.ACTION_DIM},), got {action.shape}")
        if not np.all(np.isfinite(action)):
            raise ActionError(f"action has non-finite entries: {action.tolist()}")
        p_base_ee_before = self.state.obs[:3]
        if self.state.fallen:
            self.state = self._read(p_base_ee_before, self.state.t + 1, False)
            return self.state
        lay = self.layout
        self.data.ctrl[lay.ctrl_arm] = task.arm_targets(
            np, self.data.ctrl[lay.ctrl_arm], action, lay.ctrl_arm_low, lay.ctrl_arm_high
        )
        mujoco.mj_step(self.model, self.data, nstep=lay.n_substeps)
        diverged = not physics_ok(np, self.data.qpos, self.data.qvel)
        diverged |= self.data.warning[mujoco.mjtWarning.mjWARN_BADQACC].number > 0
        self.state = self._read(p_base_ee_before, self.state.t + 1, bool(diverged))
        return self.state

    def _read(self, p_base_ee_before, t: int, failed: bool) -> TaskState:
        d = self.data
        return task_state(np, self.layout, d.qpos, d.qvel, d.site_xpos, d.xquat, self._goal, p_base_ee_before, t, failed)
