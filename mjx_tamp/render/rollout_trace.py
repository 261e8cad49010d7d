"""Trajectories of push episodes from chosen instances: in MJX (one vmapped, jitted batch) or in MuJoCo C.

The policy is a learned run's seed (offline learners or TQC) or the scripted push stored with the
instances. MJX suits GPUs (one compile, then the whole batch at once); on a CPU, MuJoCo C starts at
once. Sampling policies (BCQ) draw their own random numbers here, so an episode may differ from the
evaluator's episode on the same instance; the success statistics agree.
"""

from __future__ import annotations

from pathlib import Path

import jax
import jax.numpy as jnp
import numpy as np

from mjx_tamp.env import task
from mjx_tamp.evaluate.instances import EvalInstances
from mjx_tamp.evaluate.policies import Policy, learned_policy, scripted_policy
from mjx_tamp.evaluate.rollout import HORIZON, scripted_params
from mjx_tamp.render.errors import RenderError
from mjx_tamp.render.trajectory import Trajectory

BACKENDS = ("mjx", "mujoco")


def load_run_policy(run_dir: str | Path, epoch: int | None = None, seed_index: int = 0) -> tuple[Policy, object, int]:
    """(policy, params of seed `seed_index`, epoch) of a training run's checkpoint (default: the latest)."""
    from mjx_tamp.evaluate.checkpoints import load_policy_checkpoint
    from mjx_tamp.evaluate.run import checkpoint_epochs

    checkpoint_epochs(run_dir)  # says what to do when run_dir is no training run
    restored = load_policy_checkpoint(run_dir, epoch)
    seeds = restored.config.seeds
    if not 0 <= seed_index < seeds:
        raise RenderError(f"--seed-index {seed_index}: the run has seeds 0..{seeds - 1}")
    params = jax.tree_util.tree_map(lambda x: x[seed_index], restored.policy_params())
    return learned_policy(restored.learner), params, restored.epoch


def scripted(instances: EvalInstances) -> tuple[Policy, object]:
    """The scripted push of every instance (params with the instance axis)."""
    return scripted_policy(), scripted_params(instances)


def trace_rollouts(instances: EvalInstances, indices: list[int], policy: Policy, params, key,
                   horizon: int = HORIZON, backend: str = "mjx") -> list[Trajectory]:
    """One episode of `horizon` control steps from each chosen instance; qpos after the reset and each step.

    `params`: one policy's parameters, or per-instance ones for the whole set (the scripted push).
    A physics failure freezes the episode's state (as in the evaluator)."""
    if backend not in BACKENDS:
        raise RenderError(f"backend must be one of {BACKENDS}, got {backend!r}")
    n = len(instances)
    bad = [i for i in indices if not 0 <= i < n]
    if bad:
        raise RenderError(f"instances {bad} are not in the set (it holds {n}: indices 0..{n - 1})")
    idx = np.asarray(indices)
    starts = jax.tree_util.tree_map(lambda x: x[idx], instances.push_instances())
    if policy.per_instance_params:
        params = jax.tree_util.tree_map(lambda x: x[idx], params)
    keys = jax.random.split(key, (len(idx), horizon))
    trace = _trace_mjx if backend == "mjx" else _trace_mujoco
    qpos, at_goal = trace(instances, policy, params, starts, keys)  # (K, T + 1, nq), (K, T + 1)
    top_z = instances.scene_config.table_top_z_m
    return [Trajectory(qpos[k], task.CTRL_DT_S, np.array([*instances.p_world_goal[i, :2], top_z]), at_goal[k])
            for k, i in enumerate(indices)]


def _trace_mjx(instances: EvalInstances, policy: Policy, params, starts, keys):
    from mjx_tamp.env.mjx_env import MjxPushEnv

    env = MjxPushEnv(instances.scene(), instances.object_index)

    def episode(params, instance, keys):
        state = env.reset(instance)

        def body(c, key):
            state, carry = c
            action, carry = policy.act(params, state.task.obs, state.task.goal, carry, key)
            state = env.step(state, action)
            return (state, carry), (state.data.qpos, state.task.success & ~state.task.failed)

        _, (qpos, at_goal) = jax.lax.scan(body, (state, policy.initial_carry(())), keys)
        return jnp.concatenate([state.data.qpos[None], qpos]), jnp.concatenate([state.task.success[None], at_goal])

    run = jax.jit(jax.vmap(episode, in_axes=(0 if policy.per_instance_params else None, 0, 0)))
    qpos, at_goal = jax.device_get(run(params, jax.tree_util.tree_map(jnp.asarray, starts), keys))
    return np.asarray(qpos, float), np.asarray(at_goal)


def _trace_mujoco(instances: EvalInstances, policy: Policy, params, starts, keys):
    from mjx_tamp.env import PushEnv, PushInstance

    scene = instances.scene()
    k = len(keys)
    envs = [PushEnv(scene, instances.object_index) for _ in range(k)]
    states = [env.reset(PushInstance(starts.qpos[j], starts.ctrl[j], starts.p_world_goal[j]))
              for j, env in enumerate(envs)]
    act = jax.jit(jax.vmap(policy.act, in_axes=(0 if policy.per_instance_params else None, 0, 0, 0, 0)))
    carry = jax.tree_util.tree_map(lambda x: jnp.stack([x] * k), policy.initial_carry(()))  # instance axis first
    failed = np.zeros(k, bool)
    qpos = [[env.data.qpos.copy()] for env in envs]
    at_goal = [[bool(s.success)] for s in states]
    for t in range(keys.shape[1]):
        obs = jnp.asarray(np.stack([s.obs for s in states]), jnp.float32)
        goal = jnp.asarray(np.stack([s.goal for s in states]), jnp.float32)
        actions, carry = act(params, obs, goal, carry, keys[:, t])
        actions = np.asarray(actions, float)
        for j, env in enumerate(envs):
            failed[j] |= not np.all(np.isfinite(actions[j]))
            if not failed[j]:
                states[j] = env.step(actions[j])
                failed[j] = states[j].failed
            qpos[j].append(qpos[j][-1] if failed[j] else env.data.qpos.copy())
            at_goal[j].append(bool(states[j].success) and not failed[j])
    return np.array(qpos), np.array(at_goal)
