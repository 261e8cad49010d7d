"""One compiled MJX program for a whole evaluation: policies (checkpoints × seeds) × instances.

Each episode runs `horizon` control steps (200 at 20 Hz by default) with the policy's inference inside
the scan; only per-episode reductions are kept (no trajectories):
- `reached`: the object came within 5 cm of the goal at some step (robomimic's terminate-on-success
  rollouts; the paper's push success),
- `steps`: the first such step (horizon when never),
- `final_distance_m`: object-to-goal distance after the last step, and `final_success` (< 5 cm),
- `failed`: the physics diverged (non-finite or too fast; counted, never a crash; the env freezes, see
  mjx_env.py).
Policies are evaluated in chunks of `chunk` (padded, one compilation for all chunks), each chunk split
over the devices of a `learners.sharding.DataParallel`.
"""

from __future__ import annotations

from dataclasses import dataclass

import jax
import jax.numpy as jnp
import numpy as np

from learners.sharding import DataParallel, data_parallel
from mjx_tamp.env import task
from mjx_tamp.env.mjx_env import MjxPushEnv
from mjx_tamp.evaluate.instances import EvalInstances
from mjx_tamp.evaluate.policies import Policy

HORIZON = 200


@dataclass(frozen=True)
class EpisodeResults:
    """Arrays of shape [policies, instances] (policies = checkpoints × seeds, flattened)."""

    reached: np.ndarray
    steps: np.ndarray
    final_distance_m: np.ndarray
    final_success: np.ndarray
    failed: np.ndarray


def make_episode(env: MjxPushEnv, policy: Policy, horizon: int = HORIZON):
    """episode(params, instance, key) -> dict of scalars; vmappable over any argument."""

    def episode(params, instance, key):
        state = env.reset(instance)

        def body(c, _):
            state, carry, reached, steps, key = c
            key, sub = jax.random.split(key)
            action, carry = policy.act(params, state.task.obs, state.task.goal, carry, sub)
            state = env.step(state, action)
            steps = jnp.where(reached, steps, steps + 1)
            reached = reached | (state.task.success & ~state.task.failed)
            return (state, carry, reached, steps, key), None

        init = (state, policy.initial_carry(()), jnp.bool_(False), jnp.int32(0), key)
        (state, _, reached, steps, _), _ = jax.lax.scan(body, init, None, length=horizon)
        distance = task.object_goal_distance(jnp, state.task.obs, state.task.goal)
        return {"reached": reached, "steps": steps, "final_distance_m": distance,
                "final_success": distance < task.SUCCESS_RADIUS_M, "failed": state.task.failed}

    return episode


def make_evaluator(env: MjxPushEnv, policy: Policy, horizon: int = HORIZON, parallel: DataParallel | None = None):
    """evaluate(params [P, ...], instances [N], keys [P, N]) -> dict of [P, N] arrays, one jitted program
    with the policies split over the devices of `parallel` (default: the first device).

    For the scripted policy, params carry the instance axis instead: [N, ...] and P = 1; the instances
    are split. Pass P (or N) a multiple of the device count as host or uncommitted arrays, and each
    device receives only its part.
    """
    parallel = parallel or data_parallel(1)
    episode = make_episode(env, policy, horizon)
    if policy.per_instance_params:
        over_instances = parallel.map(episode, in_axes=(0, 0, 0))

        @jax.jit
        def evaluate(params, instances, keys):
            return jax.tree_util.tree_map(lambda x: x[None], over_instances(params, instances, keys[0]))

        return evaluate
    return jax.jit(parallel.map(jax.vmap(episode, in_axes=(None, 0, 0)), in_axes=(0, None, 0)))


def evaluate_policies(evaluate, policy: Policy, params, instances: EvalInstances, key, chunk: int = 20,
                      instance_chunk: int | None = None) -> EpisodeResults:
    """Evaluate P stacked policies (leading axis of every params leaf) on all instances with the
    program `evaluate` from `make_evaluator`; episode (i, j) uses key split(key, (P, N))[i, j] (as the
    MuJoCo backend does). See `evaluate_episodes` for `chunk` and `instance_chunk`."""
    keys = jax.random.split(key, (policy_count(policy, params), len(instances)))
    return evaluate_episodes(evaluate, policy, params, instances, keys, chunk, instance_chunk)


def evaluate_episodes(evaluate, policy: Policy, params, instances: EvalInstances, keys, chunk: int = 20,
                      instance_chunk: int | None = None) -> EpisodeResults:
    """`evaluate_policies` with every episode's key given: keys [P, N] ([1, N] for the scripted push).

    Policies go to `evaluate` `chunk` at a time and instances `instance_chunk` at a time (None: all at
    once), the last chunk of each padded by repetition (reuse `evaluate`: every call with the same chunks
    shares one compile); make the chunk that is split over devices (policies, or the scripted push's
    instances) a multiple of their count. Results do not depend on the chunks."""
    batch = jax.tree_util.tree_map(jnp.asarray, instances.push_instances())
    params = jax.device_get(params)  # host arrays: the program splits them over its devices
    n = len(instances)
    per_call = n if instance_chunk is None else min(instance_chunk, n)
    columns = []
    for start in range(0, n, per_call):
        jdx = np.minimum(np.arange(start, start + per_call), n - 1)
        part = jax.tree_util.tree_map(lambda x: x[jdx], batch)
        if policy.per_instance_params:
            out = evaluate(jax.tree_util.tree_map(lambda x: x[jdx], params), part, keys[:, jdx])
            out = {k: np.asarray(v) for k, v in out.items()}
        else:
            out = _over_policies(evaluate, params, part, keys[:, jdx], chunk)
        columns.append({k: v[:, : min(per_call, n - start)] for k, v in out.items()})
    return EpisodeResults(**{k: np.concatenate([c[k] for c in columns], axis=1) for k in columns[0]})


def _over_policies(evaluate, params, batch, keys, chunk: int) -> dict[str, np.ndarray]:
    """evaluate's [P, n] outputs for all P policies, `chunk` policies per call."""
    p = len(keys)
    outs = []
    for start in range(0, p, chunk):
        idx = np.minimum(np.arange(start, start + chunk), p - 1)
        part = jax.tree_util.tree_map(lambda x: x[idx], params)
        out = evaluate(part, batch, keys[idx])
        outs.append({k: np.asarray(v)[: min(chunk, p - start)] for k, v in out.items()})
    return {k: np.concatenate([o[k] for o in outs], axis=0) for k in outs[0]}


def policy_count(policy: Policy, params) -> int:
    """P: the policies in stacked `params` (1 for the scripted push, whose params are per instance)."""
    return 1 if policy.per_instance_params else jax.tree_util.tree_leaves(params)[0].shape[0]


def scripted_params(instances: EvalInstances) -> dict:
    return {"actions": jnp.asarray(instances.scripted_actions, dtype=jnp.float32),
            "steps": jnp.asarray(instances.scripted_steps, dtype=jnp.int32)}
