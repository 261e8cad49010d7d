"""Evaluate a training run (every checkpoint × every seed) or the scripted push on an instance set."""

from __future__ import annotations

import dataclasses
import logging
from collections.abc import Callable
from pathlib import Path

import jax
import jax.numpy as jnp
import numpy as np

from learners.sharding import DataParallel, data_parallel
from mjx_tamp.evaluate.instances import EvalInstances
from mjx_tamp.evaluate.policies import Policy, learned_policy, scripted_policy
from mjx_tamp.evaluate.results import Evaluation
from mjx_tamp.evaluate.rollout import (HORIZON, EpisodeResults, evaluate_episodes, make_evaluator, policy_count,
                                      scripted_params)
from mjx_tamp.errors import MjxTampError

log = logging.getLogger(__name__)

BACKENDS = ("mjx", "mujoco")
TARGET_ENVS = 32_768  # parallel episodes per device and MJX program call: where one GPU saturates (BENCHMARKS.md)
# On XLA:CPU, calls hold at most this many episodes, splitting the instances too when they are more:
# CPU throughput does not grow with the batch (100 2-block episodes: 66 s in one call, 64 s in four),
# and bigger programs deadlocked at times under the concurrency-optimized scheduler, which
# mjx_tamp.xla turns off only where jaxlib knows the flag (BENCHMARKS.md, known problems).
CPU_EPISODES_PER_CALL = 32


def checkpoint_epochs(run_dir: str | Path) -> list[int]:
    from learners.checkpoint import Checkpoints

    path = Path(run_dir) / "checkpoints"
    if not path.is_dir():
        raise MjxTampError(f"{run_dir} has no checkpoints/ folder: pass the --out folder of `mjx-tamp train`")
    ckpts = Checkpoints(path, read_only=True)
    try:
        return ckpts.epochs()
    finally:
        ckpts.close()


def evaluate_run(run_dir: str | Path, instances: EvalInstances, backend: str = "mjx", epochs: list[int] | None = None,
                 horizon: int = HORIZON, seed: int = 0, devices: int | list | None = None,
                 on_part: Callable[[Evaluation], None] | None = None) -> Evaluation:
    """All seeds of the run at each of `epochs` (default: every checkpoint) on all instances.

    MJX programs split the policies over `devices` (learners.sharding.data_parallel: default all of
    them). The episodes of checkpoint e use the keys split(fold_in(PRNGKey(seed), e), (seeds, N)) on
    either backend, so on XLA:CPU results do not depend on the device count; but another number of
    checkpoints per call is another batch shape, which rounds differently (on XLA:CPU too) and moves
    some contact-sensitive episodes (experiments/BENCHMARKS.md, "Evaluation noise"). For TQC runs the
    checkpoint numbers are training episodes rather than epochs. `on_part` receives the evaluation of
    each program call's checkpoints as soon as it is done (to store it before a long run ends)."""
    from mjx_tamp.evaluate.checkpoints import load_policy_checkpoint

    saved = checkpoint_epochs(run_dir)
    epochs = saved if epochs is None else list(epochs)
    if not epochs:
        raise MjxTampError(f"{run_dir} holds no checkpoints yet")
    first = load_policy_checkpoint(run_dir, epochs[0])
    policy = learned_policy(first.learner)
    seeds = first.config.seeds
    parallel = data_parallel(devices)
    log.info("evaluating on %s", parallel.describe())
    group = checkpoints_per_call(len(epochs), seeds * len(instances), parallel.size)
    run = _runner(backend, instances, policy, horizon, parallel)
    chunk = parallel.padded(group * seeds)
    parts = []
    for start in range(0, len(epochs), group):
        part = epochs[start:start + group]
        keys = [jax.random.fold_in(jax.random.PRNGKey(seed), e) for e in part]
        parts.append(run([load_policy_checkpoint(run_dir, e).policy_params() for e in part], keys, chunk))
        if on_part is not None:
            on_part(Evaluation.from_episodes(policy.name, part, seeds, parts[-1]))
    return Evaluation.from_episodes(policy.name, epochs, seeds, _concat(parts))


def evaluate_scripted(instances: EvalInstances, backend: str = "mjx", horizon: int = HORIZON, seed: int = 0,
                      devices: int | list | None = None) -> Evaluation:
    """The scripted push on every instance; MJX splits the instances over `devices` (default all)."""
    policy = scripted_policy()
    run = _runner(backend, instances, policy, horizon, data_parallel(devices))
    episodes = run([scripted_params(instances)], [jax.random.PRNGKey(seed)], 1)
    return Evaluation.from_episodes(policy.name, [0], 1, episodes)


def checkpoints_per_call(checkpoints: int, episodes_per_checkpoint: int, devices: int) -> int:
    """Checkpoints per program call: at most about TARGET_ENVS episodes per device, in calls of equal size."""
    return _equal_parts(checkpoints, max(1, TARGET_ENVS * devices // episodes_per_checkpoint))


def _cpu_instance_chunk(instances: int) -> int:
    """Instances per XLA:CPU program call: at most CPU_EPISODES_PER_CALL, in calls of equal size."""
    return _equal_parts(instances, CPU_EPISODES_PER_CALL)


def _equal_parts(total: int, most: int) -> int:
    """The size of the fewest equal parts of `total` that are at most `most` each."""
    calls = -(-total // most)
    return -(-total // calls)


def _runner(backend: str, instances: EvalInstances, policy: Policy, horizon: int, parallel: DataParallel):
    """run(params, keys, chunk) -> EpisodeResults on `backend` for the policies of several checkpoints:
    params[c] holds checkpoint c's seeds, whose episodes use keys split(keys[c], (seeds, N)); the MJX
    program is built once and takes `chunk` policies per call (on XLA:CPU at most CPU_EPISODES_PER_CALL
    episodes, splitting the instances too)."""
    if backend not in BACKENDS:
        raise MjxTampError(f"backend must be one of {BACKENDS}, got {backend!r}")
    if backend == "mujoco":
        from mjx_tamp.evaluate.cpu import evaluate_policies_cpu

        return lambda params, keys, chunk: _concat([evaluate_policies_cpu(policy, p, instances, k, horizon)
                                                    for p, k in zip(params, keys)])
    from mjx_tamp.env.mjx_env import MjxPushEnv

    evaluate = make_evaluator(MjxPushEnv(instances.scene(), instances.object_index), policy, horizon, parallel)
    cpu = jax.default_backend() == "cpu"
    instance_chunk = _cpu_instance_chunk(len(instances)) if cpu else None
    if cpu and policy.per_instance_params:  # the scripted push splits its instances over the devices
        instance_chunk = parallel.padded(instance_chunk)

    def run(params, keys, chunk):
        if cpu:  # at most CPU_EPISODES_PER_CALL episodes per call
            chunk = min(chunk, parallel.padded(max(1, CPU_EPISODES_PER_CALL // instance_chunk)))
        stacked = jax.tree_util.tree_map(lambda *x: np.concatenate(x), *params)
        episode_keys = jnp.concatenate([jax.random.split(k, (policy_count(policy, p), len(instances)))
                                        for p, k in zip(params, keys)])
        return evaluate_episodes(evaluate, policy, stacked, instances, episode_keys, chunk, instance_chunk)

    return run


def _concat(parts: list[EpisodeResults]) -> EpisodeResults:
    return EpisodeResults(**{f.name: np.concatenate([getattr(p, f.name) for p in parts])
                             for f in dataclasses.fields(EpisodeResults)})
