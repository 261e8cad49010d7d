"""Throughput of the vectorized evaluator: policy and physics steps/s for BC-RNN, BCQ and the scripted push.

    python -m experiments.bench_eval                # GPU: 2,000 rollouts (100 instances × 20 seeds) and larger
    python -m experiments.bench_eval --tiny         # CPU smoke run

Policies are freshly initialised networks of the paper's sizes (inference cost does not depend on
training); instances are planner-free reference push starts. Each size is one jitted program of
`horizon` control steps (10 physics steps each). Also measures (at the first size) the compile
time with a warm persistent compilation cache, and projects Experiment 1's whole evaluation
(6 policies × 20 seeds × 41 checkpoints × 100 instances × 200 steps).
"""

from __future__ import annotations

import argparse
import json
import tempfile
import time

import jax
import numpy as np

from experiments.device_memory import peak_memory_gib
from learners import BCQConfig, BCRNNConfig, Spec, make_learner
from learners.normalize import NormStats
from mjx_tamp.env.mjx_env import MjxPushEnv
from mjx_tamp.env import task
from mjx_tamp.evaluate.instances import reference_instances
from mjx_tamp.evaluate.policies import learned_policy, scripted_policy
from mjx_tamp.evaluate.rollout import make_evaluator, scripted_params

EXP1_POLICY_STEPS = 6 * 20 * 41 * 100 * 200


def learned_params(algo_config, n_policies: int):
    learner = make_learner(algo_config)
    norm = NormStats(np.zeros(task.OBS_DIM, np.float32), np.ones(task.OBS_DIM, np.float32),
                     np.zeros(task.GOAL_DIM, np.float32), np.ones(task.GOAL_DIM, np.float32))
    spec = Spec(norm, task.OBS_DIM, task.GOAL_DIM)
    keys = jax.random.split(jax.random.PRNGKey(0), n_policies)
    states = jax.vmap(learner.init, in_axes=(0, None))(keys, spec)
    return learned_policy(learner), jax.vmap(learner.policy)(states)


def time_program(env, policy, params, instances, horizon, per_instance, warm_cache: bool) -> dict:
    batch = jax.tree_util.tree_map(np.asarray, instances.push_instances())
    p = 1 if per_instance else jax.tree_util.tree_leaves(params)[0].shape[0]
    keys = jax.random.split(jax.random.PRNGKey(1), (p, len(instances)))
    timings = {}
    for label in ("cold", "warm_cache")[: 1 + warm_cache]:
        evaluate = make_evaluator(env, policy, horizon)  # a fresh function: only the persistent cache helps
        start = time.perf_counter()
        compiled = evaluate.lower(params, batch, keys).compile()
        timings[f"compile_{label}_s"] = time.perf_counter() - start
    jax.block_until_ready(compiled(params, batch, keys))
    start = time.perf_counter()
    out = jax.block_until_ready(compiled(params, batch, keys))
    seconds = time.perf_counter() - start
    episodes = p * len(instances)
    record = {"rollouts": episodes, "seconds": seconds, "policy_steps_per_s": episodes * horizon / seconds,
              "physics_steps_per_s": episodes * horizon * env.layout.n_substeps / seconds,
              "physics_failures": int(np.asarray(out["failed"]).sum()), **timings}
    if (peak_gib := peak_memory_gib()) is not None:
        record["peak_gpu_memory_gib"] = peak_gib
    return record


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tiny", action="store_true")
    parser.add_argument("--seeds", type=int, nargs="*", default=[20, 160], help="policies per program (× instances)")
    parser.add_argument("--instances", type=int, default=100)
    parser.add_argument("--horizon", type=int, default=200)
    parser.add_argument("--out")
    args = parser.parse_args(argv)
    if args.tiny:
        args.seeds, args.instances, args.horizon = [2], 2, 2
    jax.config.update("jax_compilation_cache_dir", tempfile.mkdtemp(prefix="mjx_tamp_jax_cache_"))
    jax.config.update("jax_persistent_cache_min_compile_time_secs", 0)

    instances = reference_instances(args.instances, seed=0, horizon=args.horizon)
    env = MjxPushEnv(instances.scene())
    records = []
    for name, algo in (("bc-rnn", BCRNNConfig()), ("bcq", BCQConfig()), ("scripted", None)):
        for i, seeds in enumerate(args.seeds):
            if algo is None:
                tiled = instances.tile(seeds)  # the scripted push has no seeds: as many rollouts by repetition
                record = time_program(env, scripted_policy(), scripted_params(tiled), tiled, args.horizon, True, i == 0)
            else:
                policy, params = learned_params(algo, seeds)
                record = time_program(env, policy, params, instances, args.horizon, False, i == 0)
            record |= {"policy": name, "seeds": seeds, "instances": args.instances}
            records.append(record)
            print(json.dumps(record), flush=True)

    device = jax.devices()[0].device_kind
    print(f"\ndevice: {device}; horizon {args.horizon} control steps × {env.layout.n_substeps} physics steps")
    print("| policy | rollouts | policy steps/s | physics steps/s | compile s (cold / warm cache) | peak GPU GiB | Exp. 1 eval at this rate |")
    print("|---|---|---|---|---|---|---|")
    for r in records:
        minutes = EXP1_POLICY_STEPS / r["policy_steps_per_s"] / 60
        print(f"| {r['policy']} | {r['rollouts']:,} | {r['policy_steps_per_s']:,.0f} | {r['physics_steps_per_s']:,.0f} | "
              f"{r['compile_cold_s']:.1f} / {r.get('compile_warm_cache_s', float('nan')):.1f} | {r.get('peak_gpu_memory_gib', float('nan')):.2f} | {minutes:.1f} min |")
    if args.out:
        with open(args.out, "w") as f:
            json.dump({"device": device, "records": records}, f, indent=1)


if __name__ == "__main__":
    main()
