"""Evaluate a training run (every checkpoint × every seed) or the scripted push on an instance set."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import jax
import numpy as np

from mjx_tamp.evaluate.instances import EvalInstances
from mjx_tamp.evaluate.policies import Policy, learned_policy, scripted_policy
from mjx_tamp.evaluate.results import Evaluation
from mjx_tamp.evaluate.rollout import HORIZON, EpisodeResults, evaluate_policies, make_evaluator, scripted_params
from mjx_tamp.errors import MjxTampError

BACKENDS = ("mjx", "mujoco")
TARGET_ENVS = 32_768  # parallel episodes per MJX program call: where one GPU saturates (BENCHMARKS.md)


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
                 horizon: int = HORIZON, seed: int = 0) -> Evaluation:
    """All seeds of the run at each of `epochs` (default: every checkpoint) on all instances.

    For TQC runs the checkpoint numbers are training episodes rather than epochs."""
    from learners.checkpoint import load_checkpoint
    from learners.tqc_checkpoint import is_tqc_run, load_tqc_checkpoint

    saved = checkpoint_epochs(run_dir)
    epochs = saved if epochs is None else list(epochs)
    if not epochs:
        raise MjxTampError(f"{run_dir} holds no checkpoints yet")
    load = load_tqc_checkpoint if is_tqc_run(run_dir) else load_checkpoint
    first = load(run_dir, epochs[0])
    policy = learned_policy(first.learner)
    seeds = first.config.seeds
    group = max(1, min(len(epochs), TARGET_ENVS // (seeds * len(instances))))  # checkpoints per program call
    run = _runner(backend, instances, policy, horizon)
    parts = []
    for start in range(0, len(epochs), group):
        params = [load(run_dir, e).policy_params() for e in epochs[start:start + group]]
        stacked = jax.tree_util.tree_map(lambda *x: np.concatenate(x), *params)  # [checkpoints * seeds, ...]
        key = jax.random.fold_in(jax.random.PRNGKey(seed), start)
        parts.append(run(stacked, key, group * seeds))
    episodes = EpisodeResults(**{f.name: np.concatenate([getattr(p, f.name) for p in parts])
                                 for f in dataclasses.fields(EpisodeResults)})
    return Evaluation.from_episodes(policy.name, epochs, seeds, episodes)


def evaluate_scripted(instances: EvalInstances, backend: str = "mjx", horizon: int = HORIZON, seed: int = 0) -> Evaluation:
    policy = scripted_policy()
    run = _runner(backend, instances, policy, horizon)
    episodes = run(scripted_params(instances), jax.random.PRNGKey(seed), 1)
    return Evaluation.from_episodes(policy.name, [0], 1, episodes)


def _runner(backend: str, instances: EvalInstances, policy: Policy, horizon: int):
    """run(params, key, chunk) -> EpisodeResults on `backend`; the MJX program is built once."""
    if backend not in BACKENDS:
        raise MjxTampError(f"backend must be one of {BACKENDS}, got {backend!r}")
    if backend == "mujoco":
        from mjx_tamp.evaluate.cpu import evaluate_policies_cpu

        return lambda params, key, chunk: evaluate_policies_cpu(policy, params, instances, key, horizon)
    from mjx_tamp.env.mjx_env import MjxPushEnv

    evaluate = make_evaluator(MjxPushEnv(instances.scene(), instances.object_index), policy, horizon)
    return lambda params, key, chunk: evaluate_policies(evaluate, policy, params, instances, key, chunk)
