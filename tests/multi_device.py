"""Checks that need several devices, run in a subprocess with 4 fake CPU devices.

XLA fixes the device count when JAX starts, so `run_check` starts `python -m tests.multi_device CHECK
OUT ARGS...` with --xla_force_host_platform_device_count appended to XLA_FLAGS. Each check runs the
same work on 1 device and on several, all in the one process (meshes over the first k devices), and
writes the results as .npz files under OUT for the test to compare; it prints one JSON line of facts.
"""

from __future__ import annotations

import dataclasses
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
DEVICES = 4
COLLECTIVES = ("all-reduce", "all-gather", "all-to-all", "collective-permute", "reduce-scatter")


def run_check(check: str, out: Path, *args: str, timeout: int = 600) -> dict:
    """Run `check` with DEVICES fake CPU devices; its JSON line, after asserting that it succeeded."""
    flags = f"{os.environ.get('XLA_FLAGS', '')} --xla_force_host_platform_device_count={DEVICES}".strip()
    env = {**os.environ, "XLA_FLAGS": flags,
           "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")])}
    proc = subprocess.run([sys.executable, "-m", "tests.multi_device", check, str(out), *args],
                          capture_output=True, text=True, env=env, cwd=ROOT, timeout=timeout)
    assert proc.returncode == 0, proc.stderr[-4000:]
    return json.loads(proc.stdout.strip().splitlines()[-1])


def load(path: Path) -> dict[str, np.ndarray]:
    with np.load(path) as f:
        return dict(f)


def _save(path: Path, tree) -> None:
    import jax

    leaves = jax.tree_util.tree_leaves_with_path(jax.device_get(tree))
    np.savez(path, **{jax.tree_util.keystr(k): np.asarray(v) for k, v in leaves})


def train(out: Path, data: str) -> dict:
    """BC-RNN, 4 seeds, 3 epochs: straight on 1 device; on 4 devices for epochs 1-2 (resumed after
    epoch 1) and resumed for epoch 3 on 3 devices (4 seeds padded to 6)."""
    import jax

    from learners import fit, load_checkpoint, load_dataset, seed_keys
    from learners.sharding import data_parallel
    from learners.train import programs, spec_of
    from tests.learners.tiny import tiny_config

    config = tiny_config("bc-rnn", data, seeds=4, epochs=3, checkpoint_every=1)
    one = fit(config, out / "one", progress=False, devices=1)
    fit(dataclasses.replace(config, epochs=1), out / "many", progress=False, devices=4)
    fit(dataclasses.replace(config, epochs=2), out / "many", progress=False, devices=4)
    many = fit(config, out / "many", progress=False, devices=3)
    _save(out / "one_state.npz", one.state)
    _save(out / "many_state.npz", many.state)
    _save(out / "many_loaded.npz", load_checkpoint(out / "many").state)

    dataset = load_dataset(config.data, config.algo.needs_next_obs)
    parallel = data_parallel(4)
    progs = programs(config, dataset.action_dim, parallel)
    runners, data = progs.start(seed_keys(config), spec_of(dataset), dataset.data)
    hlo = progs.epoch.lower(runners, data).compile().as_text()
    return {"one_devices": one.devices, "many_devices": many.devices, "resumed_from": many.resumed_from,
            "checkpoints": [Path(c).name for c in many.checkpoints],
            "rows_per_device": sorted({s.data.shape[0] for s in jax.tree.leaves(runners)[0].addressable_shards}),
            "collectives": [c for c in COLLECTIVES if c in hlo]}


def evaluate_toy(out: Path) -> dict:
    """The evaluator on a point toy env (no MJX: compiles in seconds): 5 stochastic BCQ policies ×
    3 instances on 1 device (one chunk of 5; chunks of 2 × 2 instances) and on 4 (one chunk of 8;
    chunks of 4), and the scripted policy (instances split: 3 on 4 devices; 2 per call on 1)."""
    import jax

    from learners import BCQConfig
    from learners.sharding import data_parallel
    from mjx_tamp.evaluate.policies import scripted_policy
    from mjx_tamp.evaluate.rollout import evaluate_policies, make_evaluator, scripted_params
    from experiments.bench_eval import learned_params

    instances = _point_instances(3)
    env = _PointPushEnv()
    policy, params = learned_params(BCQConfig(critic_layers=(16,), vae_layers=(16,), actor_layers=(16,),
                                              num_action_samples_act=8), 5)
    key = jax.random.PRNGKey(3)
    for name, devices, chunk, instance_chunk in (("bcq_1", 1, 5, None), ("bcq_1_split", 1, 2, 2),
                                                 ("bcq_4", 4, 8, None), ("bcq_4_chunks", 4, 4, None)):
        evaluate = make_evaluator(env, policy, 6, data_parallel(devices))
        results = evaluate_policies(evaluate, policy, params, instances, key, chunk, instance_chunk)
        np.savez(out / f"{name}.npz", **dataclasses.asdict(results))
    scripted = scripted_policy()
    for name, devices, instance_chunk in (("scripted_1", 1, None), ("scripted_1_split", 1, 2), ("scripted_4", 4, None)):
        evaluate = make_evaluator(env, scripted, 6, data_parallel(devices))
        results = evaluate_policies(evaluate, scripted, scripted_params(instances), instances, key,
                                    instance_chunk=instance_chunk)
        np.savez(out / f"{name}.npz", **dataclasses.asdict(results))
    return {}


def evaluate_mjx(out: Path, data: str, instances_path: str) -> dict:
    """`evaluate_run` of a BC-RNN run (3 seeds, 2 checkpoints) on 1 device (one checkpoint per call)
    and on 4 (both checkpoints in one call of 8 policies: 6 padded)."""
    from learners import fit
    from mjx_tamp.evaluate import run
    from mjx_tamp.evaluate.instances import load_instances
    from tests.learners.tiny import tiny_config

    fit(tiny_config("bc-rnn", data, seeds=3, epochs=2, checkpoint_every=1), out / "run", progress=False, devices=1)
    instances = load_instances(instances_path)
    run.TARGET_ENVS = 3 * len(instances)  # one checkpoint's episodes per device and call
    for devices in (1, 4):
        evaluation = run.evaluate_run(out / "run", instances, horizon=3, devices=devices)
        np.savez(out / f"run_{devices}.npz", **dataclasses.asdict(evaluation))
    return {}


class _PointPushEnv:
    """tests.online.toy.PointEnv started from push instances: qpos[:3] is the point, p_world_goal the goal."""

    def __init__(self):
        from tests.online.toy import PointEnv

        self.env = PointEnv()

    def reset(self, instance):
        from tests.online.toy import PointInstance

        return self.env.reset(PointInstance(instance.qpos[:3], instance.p_world_goal))

    def step(self, state, action):
        return self.env.step(state, action)


def _point_instances(n: int):
    from models import SceneConfig
    from mjx_tamp.evaluate.instances import EvalInstances

    rng = np.random.default_rng(0)
    actions = rng.uniform(-1, 1, (n, 6, 7)).astype(np.float32)
    return EvalInstances(qpos=rng.uniform(-0.3, 0.3, (n, 3)).astype(np.float32), ctrl=np.zeros((n, 1), np.float32),
                         p_world_goal=rng.uniform(-0.3, 0.3, (n, 3)).astype(np.float32), scripted_actions=actions,
                         scripted_steps=np.array([6, 3, 5][:n]), scene_config=SceneConfig(n_objects=1))


CHECKS = {"train": train, "evaluate-toy": evaluate_toy, "evaluate-mjx": evaluate_mjx}

if __name__ == "__main__":
    check, out, *rest = sys.argv[1:]
    Path(out).mkdir(parents=True, exist_ok=True)
    print(json.dumps(CHECKS[check](Path(out), *rest)))
