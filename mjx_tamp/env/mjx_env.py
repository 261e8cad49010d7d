"""The push environment on MJX: pure `reset` / `step`, jit- and vmap-able, for GPU batches.

The MJX model is closed over (never a jit argument: that would recompile on every call).
A non-finite action or a diverged physics state (state.physics_ok) marks the env `failed` and freezes
its state; it never silently carries NaNs forward. An env whose object has left the table (`fallen`)
freezes too: with no floor for blocks it would fall for ever, and its observations with it.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp
from flax import struct
from mujoco import mjx

from models.scene import Scene
from mjx_tamp.env import task
from mjx_tamp.env.instance import PushInstance
from mjx_tamp.env.layout import PushLayout
from mjx_tamp.env.state import TaskState, physics_ok, task_state
from mjx_tamp.errors import ActionError


@struct.dataclass
class MjxPushState:
    data: mjx.Data
    task: TaskState
    p_world_goal: jax.Array  # (3,)


class MjxPushEnv:
    def __init__(self, scene: Scene, object_index: int = 0):
        self.scene = scene
        self.model = scene.model()
        self.mjx_model = mjx.put_model(self.model)
        self.layout = PushLayout.from_model(self.model, scene.objects[object_index].name, scene.table.top_z)

    def reset(self, instance: PushInstance) -> MjxPushState:
        data = mjx.make_data(self.mjx_model).replace(
            qpos=jnp.asarray(instance.qpos), ctrl=jnp.asarray(instance.ctrl)
        )
        data = mjx.forward(self.mjx_model, data)
        goal = jnp.asarray(instance.p_world_goal)
        return MjxPushState(data=data, task=self._read(data, goal, None, 0, jnp.bool_(False)), p_world_goal=goal)

    def step(self, state: MjxPushState, action: jax.Array) -> MjxPushState:
        if action.shape != (task.ACTION_DIM,):
            raise ActionError(f"action must have shape ({task.ACTION_DIM},) per env (vmap for batches), got {action.shape}")
        lay = self.layout
        finite = jnp.all(jnp.isfinite(action))
        action = jnp.where(finite, action, 0.0)
        data = state.data
        ctrl_arm = task.arm_targets(jnp, data.ctrl[lay.ctrl_arm], action, lay.ctrl_arm_low, lay.ctrl_arm_high)
        stepped = data.replace(ctrl=data.ctrl.at[lay.ctrl_arm].set(ctrl_arm))
        stepped = jax.lax.fori_loop(0, lay.n_substeps, lambda _, d: mjx.step(self.mjx_model, d), stepped)
        frozen = state.task.failed | state.task.fallen
        failed = state.task.failed | ~frozen & ~(finite & physics_ok(jnp, stepped.qpos, stepped.qvel))
        advance = ~frozen & ~failed
        data = jax.tree_util.tree_map(lambda new, old: jnp.where(advance, new, old), stepped, data)
        task_now = self._read(data, state.p_world_goal, state.task.obs[:3], state.task.t + 1, failed)
        return state.replace(data=data, task=task_now)

    def _read(self, data: mjx.Data, goal, p_base_ee_before, t, failed) -> TaskState:
        return task_state(
            jnp, self.layout, data.qpos, data.qvel, data.site_xpos, data.xquat, goal, p_base_ee_before, t, failed
        )
