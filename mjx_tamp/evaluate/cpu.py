"""The same evaluation on MuJoCo C, for users without a GPU: same policies, same results format.

All instances of one policy step together: one batched (jitted) policy call per control step, then
each env's physics, spread over threads (mj_step releases the GIL). Sampling policies (BCQ) draw other
random numbers than in MJX, so their verdicts agree in distribution, not episode by episode.
"""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor

import jax
import jax.numpy as jnp
import numpy as np

from mjx_tamp.env import PushEnv, task
from mjx_tamp.env.instance import PushInstance
from mjx_tamp.evaluate.instances import EvalInstances
from mjx_tamp.evaluate.policies import Policy
from mjx_tamp.evaluate.rollout import HORIZON, EpisodeResults


def evaluate_policies_cpu(policy: Policy, params, instances: EvalInstances, key, horizon: int = HORIZON,
                          workers: int = 2) -> EpisodeResults:
    scene = instances.scene()
    n = len(instances)
    envs = [PushEnv(scene, instances.object_index) for _ in range(n)]
    param_axis = 0 if policy.per_instance_params else None
    act = jax.jit(jax.vmap(policy.act, in_axes=(param_axis, 0, 0, 0, 0)))
    p = 1 if policy.per_instance_params else jax.tree_util.tree_leaves(params)[0].shape[0]
    keys = jax.random.split(key, (p, n))
    rows = []
    with ThreadPoolExecutor(workers) as pool:
        for i in range(p):
            params_i = params if policy.per_instance_params else jax.tree_util.tree_map(lambda x: x[i], params)
            rows.append(_episodes(envs, instances, act, policy, params_i, keys[i], horizon, pool))
    return EpisodeResults(**{k: np.stack([r[k] for r in rows]) for k in rows[0]})


def _episodes(envs, instances, act, policy, params, keys, horizon, pool) -> dict:
    n = len(envs)
    states = [env.reset(PushInstance(instances.qpos[j], instances.ctrl[j], instances.p_world_goal[j]))
              for j, env in enumerate(envs)]
    # one episode's carry stacked per instance (a batched initial_carry may put its batch axis elsewhere)
    carry = jax.tree_util.tree_map(lambda x: jnp.stack([x] * n), policy.initial_carry(()))
    reached = np.zeros(n, bool)
    steps = np.zeros(n, np.int32)
    failed = np.zeros(n, bool)
    for _ in range(horizon):
        split = jax.vmap(jax.random.split)(keys)
        keys, sub = split[:, 0], split[:, 1]
        obs = jnp.asarray(np.stack([s.obs for s in states]), jnp.float32)
        goal = jnp.asarray(np.stack([s.goal for s in states]), jnp.float32)
        actions, carry = act(params, obs, goal, carry, sub)
        actions = np.asarray(actions, dtype=float)
        failed |= ~np.all(np.isfinite(actions), axis=1)

        def step(j):
            if failed[j]:
                return states[j]
            return envs[j].step(actions[j])

        states = list(pool.map(step, range(n)))
        failed |= np.array([s.failed for s in states])
        steps = np.where(reached, steps, steps + 1)
        reached |= np.array([bool(s.success) for s in states]) & ~failed
    distance = np.array([float(task.object_goal_distance(np, s.obs, s.goal)) for s in states])
    return {"reached": reached, "steps": steps, "final_distance_m": distance,
            "final_success": distance < task.SUCCESS_RADIUS_M, "failed": failed}
