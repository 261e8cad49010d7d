"""The noise floor of a push-success rate: how far it moves under changes that should not matter.

    python -m experiments.bench_eval_noise --instances eval_2obj.npz --out noise_2obj.json
    python -m experiments.bench_eval_noise --instances eval_2obj.npz --run RUN_DIR --epoch 250 --out noise.json

The reference is MuJoCo C on the stored instances (the backend the demonstrations and instances come
from). Against it, for the scripted push and, with `--run`, every seed of one checkpoint:
- MuJoCo C with the pushed block's start moved by N(0, `--offset-mm`) in x and y, `--offsets` draws:
  the contact physics' own sensitivity to sub-millimetre differences;
- MJX in float32 with `--chunks` instances per program call: another batch shape rounds differently,
  and closed-loop contact amplifies it (BENCHMARKS.md, "Evaluation noise"). Each chunk size compiles
  its own program (tens of seconds on a CPU).
Each variant gets its success rate and the number of episodes whose verdict differs from the reference.
`--solver-iterations N` runs every variant with N Newton iterations per physics step instead of the
model's 10 (with 4, the contact solve stopped short: BENCHMARKS.md, "The noise floor of a push rate").
A learned policy's episode (seed i, instance j) uses the key split(fold_in(PRNGKey(seed), epoch),
(seeds, N))[i, j] on every variant, as `mjx-tamp evaluate` does.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
from pathlib import Path

import jax
import numpy as np

from mjx_tamp.env.layout import PushLayout
from mjx_tamp.errors import MjxTampError
from mjx_tamp.evaluate.instances import EvalInstances, load_instances
from mjx_tamp.evaluate.policies import Policy, learned_policy, scripted_policy
from mjx_tamp.evaluate.rollout import HORIZON, evaluate_policies, make_evaluator, policy_count, scripted_params


def offset_blocks(instances: EvalInstances, sd_m: float, seed: int) -> EvalInstances:
    """The instances with the pushed block's start moved by N(0, sd_m) in world x and y."""
    scene = instances.scene()
    obj = PushLayout.from_model(scene.model(), scene.objects[instances.object_index].name, scene.table.top_z).qpos_obj
    qpos = instances.qpos.copy()
    qpos[:, obj:obj + 2] += np.random.default_rng(seed).normal(0.0, sd_m, (len(qpos), 2))
    return dataclasses.replace(instances, qpos=qpos)


def reached_mujoco(policy: Policy, params, instances: EvalInstances, key, horizon: int) -> np.ndarray:
    """[P, N] verdicts on MuJoCo C; episode (i, j) uses split(key, (P, N))[i, j] on both backends."""
    from mjx_tamp.evaluate.cpu import evaluate_policies_cpu

    return evaluate_policies_cpu(policy, params, instances, key, horizon).reached


def reached_mjx(policy: Policy, params, instances: EvalInstances, key, horizon: int, instance_chunk: int) -> np.ndarray:
    """[P, N] verdicts on MJX, `instance_chunk` instances and all P policies per program call."""
    from mjx_tamp.env.mjx_env import MjxPushEnv

    evaluate = make_evaluator(MjxPushEnv(instances.scene(), instances.object_index), policy, horizon)
    chunk = policy_count(policy, params)
    return evaluate_policies(evaluate, policy, params, instances, key, chunk, instance_chunk).reached


def variant(name: str, reached: np.ndarray, reference: np.ndarray, **info) -> dict:
    """One variant's record: success rate (overall and per seed) and verdicts changed against the reference."""
    return {"variant": name, **info, "success_rate": float(reached.mean()),
            "success_rate_per_seed": reached.mean(axis=1).round(4).tolist(),
            "changed_verdicts": int((reached != reference).sum()), "episodes": int(reached.size)}


def noise(policy: Policy, params, instances: EvalInstances, key, horizon: int, chunks: list[int],
          offsets: int, offset_m: float) -> dict:
    """The reference, the MuJoCo C offset draws and the MJX chunk sizes for one policy, with a summary."""
    reference = reached_mujoco(policy, params, instances, key, horizon)
    records = [variant("mujoco", reference, reference)]
    for draw in range(offsets):
        moved = offset_blocks(instances, offset_m, draw)
        records.append(variant("mujoco_offset", reached_mujoco(policy, params, moved, key, horizon), reference,
                               offset_m=offset_m, draw=draw))
    for chunk in chunks:
        records.append(variant("mjx", reached_mjx(policy, params, instances, key, horizon, chunk), reference,
                               instance_chunk=chunk))
    summary = {}
    for name in ("mujoco_offset", "mjx"):
        rates = [r["success_rate"] for r in records if r["variant"] == name]
        if rates:
            summary[name] = {"mean": float(np.mean(rates)), "min": min(rates), "max": max(rates), "variants": len(rates)}
    return {"policy": policy.name, "reference_success_rate": float(reference.mean()), "summary": summary,
            "variants": records}


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--instances", required=True, help="instance file (.npz) from `mjx-tamp instances`")
    parser.add_argument("--run", help="the --out folder of `mjx-tamp train` (adds its checkpoint at --epoch)")
    parser.add_argument("--epoch", type=int, help="checkpoint of --run")
    parser.add_argument("--seed", type=int, default=0, help="seeds the learned policy's sampling, as in `mjx-tamp evaluate`")
    parser.add_argument("--chunks", type=int, nargs="*", default=[7, 16, 25, 32, 50, 100],
                        help="MJX instances per program call, one variant each")
    parser.add_argument("--offsets", type=int, default=5, help="MuJoCo C draws of moved block starts")
    parser.add_argument("--offset-mm", type=float, default=0.5, help="sd of each block start's move in x and y [mm]")
    parser.add_argument("--horizon", type=int, default=HORIZON)
    parser.add_argument("--solver-iterations", type=int,
                        help="Newton iterations per physics step on both backends (default: the model's, 10)")
    parser.add_argument("--out", required=True)
    args = parser.parse_args(argv)
    if (args.run is None) != (args.epoch is None):
        raise MjxTampError("pass --run and --epoch together (a run's checkpoint), or neither (the scripted push only)")
    if any(c < 1 for c in args.chunks) or args.offsets < 0 or args.offset_mm < 0 or args.horizon < 1 \
            or (args.solver_iterations is not None and args.solver_iterations < 1):
        raise MjxTampError("--chunks, --horizon and --solver-iterations must be >= 1; --offsets and --offset-mm >= 0")
    instances = load_instances(args.instances)
    if args.solver_iterations is not None:
        scene_config = dataclasses.replace(instances.scene_config, solver_iterations=args.solver_iterations)
        instances = dataclasses.replace(instances, scene_config=scene_config)
    common = dict(instances=instances, horizon=args.horizon, chunks=args.chunks, offsets=args.offsets,
                  offset_m=args.offset_mm / 1000)
    results = [noise(scripted_policy(), scripted_params(instances), key=jax.random.PRNGKey(0), **common)]
    if args.run is not None:
        from mjx_tamp.evaluate.checkpoints import load_policy_checkpoint

        restored = load_policy_checkpoint(args.run, args.epoch)
        key = jax.random.fold_in(jax.random.PRNGKey(args.seed), args.epoch)
        results.append(noise(learned_policy(restored.learner), restored.policy_params(), key=key, **common)
                       | {"epoch": args.epoch})
    record = {"instances": str(args.instances), "instances_source": instances.source, "run": args.run,
              "solver_iterations": instances.scene().model().opt.iterations,
              "device": jax.devices()[0].device_kind, "results": results}
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out).write_text(json.dumps(record, indent=1))
    for r in results:
        print(f"{r['policy']}: MuJoCo C {r['reference_success_rate']:.3f}; "
              + "; ".join(f"{k} mean {v['mean']:.3f} [{v['min']:.3f}, {v['max']:.3f}] over {v['variants']}"
                          for k, v in r["summary"].items()))


if __name__ == "__main__":
    main()
