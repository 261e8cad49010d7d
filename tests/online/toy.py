"""A goal-reaching toy without MJX: a point in the table plane that the action moves directly.

It has the push task's interface (mjx_tamp.env.state.TaskState, the 14-D observation layout with the
point as both end-effector and object), so the real training round runs on it in seconds.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp
import numpy as np
from flax import struct

from mjx_tamp.env import task
from mjx_tamp.env.state import TaskState
from mjx_tamp.online import OnlineConfig, with_overrides

STEP_M = 0.05  # displacement per control step at full action [m]
BOUND_M = 0.4
IDENTITY = jnp.asarray([1.0, 0.0, 0.0, 0.0])


@struct.dataclass
class PointInstance:
    p_start: jnp.ndarray  # (3,) [m]
    goal: jnp.ndarray     # (3,) [m]


@struct.dataclass
class PointState:
    task: TaskState


class PointEnv:
    """Actions 0 and 1 move the point in x and y by up to STEP_M; success within 5 cm of the goal."""

    def reset(self, instance: PointInstance) -> PointState:
        return PointState(self._task(instance.p_start, instance.goal, jnp.bool_(False), 0))

    def step(self, state: PointState, action) -> PointState:
        p = state.task.obs[:3] + STEP_M * jnp.clip(action[:3], -1.0, 1.0) * jnp.asarray([1.0, 1.0, 0.0])
        failed = state.task.failed | ~jnp.all(jnp.isfinite(action))
        p = jnp.where(failed, state.task.obs[:3], jnp.clip(p, -BOUND_M, BOUND_M))
        return PointState(self._task(p, state.task.goal, failed, state.task.t + 1))

    def _task(self, p, goal, failed, t) -> TaskState:
        obs = jnp.concatenate([p, IDENTITY, p, IDENTITY])
        return TaskState(obs=obs, goal=goal, velocity=jnp.zeros(task.VELOCITY_DIM),
                         reward=task.dense_reward(jnp, obs, goal), success=task.is_success(jnp, obs, goal),
                         fallen=jnp.bool_(False), failed=failed, t=t)


class NoContacts:
    kinds = ()

    def __call__(self, state):
        return jnp.zeros((0,), bool)


def sample_instances(n: int, seed: int = 0) -> PointInstance:
    """Starts and goals uniform in a 0.6 m square."""
    rng = np.random.default_rng(seed)
    xy = lambda: np.concatenate([rng.uniform(-0.3, 0.3, (n, 2)), np.zeros((n, 1))], axis=1)
    return PointInstance(jnp.asarray(xy(), jnp.float32), jnp.asarray(xy(), jnp.float32))


TOY = {"tqc.hidden": "[64, 64]", "tqc.batch_size": "256", "her.buffer_size": "100000",
       "envs": "16", "horizon": "20", "updates_per_step": "4", "checkpoint_every": "160"}


def toy_config(**fields) -> OnlineConfig:
    """RL Zoo's TQC + HER settings with small networks and batches, 16 envs, 20-step episodes."""
    overrides = {**TOY, **{k: str(v) for k, v in fields.items()}}
    return with_overrides(OnlineConfig(instances="toy"), overrides)


def rollout_success(tqc, params, instances: PointInstance, horizon: int) -> np.ndarray:
    """Whether the deterministic policy reaches each instance's goal within `horizon` steps."""
    env = PointEnv()

    def episode(params, instance):
        def body(c, _):
            state, carry = c
            action, carry = tqc.act(params, state.task.obs, state.task.goal, carry, None)
            state = env.step(state, action)
            return (state, carry), state.task.success

        init = (env.reset(instance), tqc.initial_carry(()))
        return jnp.any(jax.lax.scan(body, init, None, length=horizon)[1])

    return np.asarray(jax.jit(jax.vmap(episode, in_axes=(None, 0)))(params, instances))
