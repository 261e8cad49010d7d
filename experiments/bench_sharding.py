"""Scaling over the devices of one host: Experiment 1's training and evaluation on the first k of N devices.

    python -m experiments.bench_sharding --out experiments/results_sharding.json   # GPU host: all visible GPUs
    python -m experiments.bench_sharding --tiny                                    # CPU: 4 fake devices

Training (learners.sharding via the programs `fit` runs): 20 seeds of BC-RNN and of BCQ with the paper's
settings on synthetic data of the paper's size (1000 demos, learners/synthetic.py); one warm-up epoch
(compile), then `--epochs` timed epochs of 100 gradient steps + 10 validation batches. Two workloads at
each k: "strong", Experiment 1's unit (the 20 seeds split over k devices), and "weak", 20 seeds per
device (k configurations side by side, as a sweep places them). Evaluation (mjx_tamp.evaluate): one
Experiment 1 run of each learner (20 seeds × 41 checkpoints, freshly initialised networks of the paper's
sizes) on 100 reference instances for 200 control steps, in program calls of `mjx-tamp evaluate`'s size
(about TARGET_ENVS episodes per device), compiled ahead of timing.

Scaling efficiency at k devices = throughput_k / (k × throughput_1) for the same workload (weak: per
device). Every result at k is compared with k = 1 for the same seeds and keys: losses and learner states
(relative difference), success flags (episodes that differ) and final distances. `--parts` and `--algos`
select rows; rows merge into an existing `--out` file, so the parts can run as separate commands.
"""

from __future__ import annotations

import sys

if __name__ == "__main__" and "--tiny" in sys.argv:  # fake CPU devices exist only if set before JAX starts
    from mjx_tamp.xla import configure_cpu

    configure_cpu(("--xla_force_host_platform_device_count=4",))

import argparse  # noqa: E402
import json  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import jax  # noqa: E402
import jax.numpy as jnp  # noqa: E402
import numpy as np  # noqa: E402

from experiments.bench_eval import learned_params  # noqa: E402
from experiments.bench_learners import PAPER, TINY, _config, _dataset  # noqa: E402
from learners import DataConfig, load_dataset, seed_keys  # noqa: E402
from learners.registry import config_class  # noqa: E402
from learners.sharding import data_parallel  # noqa: E402
from learners.train import programs, spec_of  # noqa: E402
from mjx_tamp.env.mjx_env import MjxPushEnv  # noqa: E402
from mjx_tamp.evaluate.instances import reference_instances  # noqa: E402
from mjx_tamp.evaluate.rollout import evaluate_policies, make_evaluator  # noqa: E402
from mjx_tamp.evaluate.run import checkpoints_per_call  # noqa: E402

TARGET = 0.85  # scaling efficiency from 1 to all devices
EVAL_PAPER = {"seeds": 20, "checkpoints": 41, "instances": 100, "horizon": 200}
EVAL_TINY = {"seeds": 3, "checkpoints": 2, "instances": 2, "horizon": 3}


def main(argv=None) -> None:
    args = _parser().parse_args(argv)
    args.scan = False  # read by bench_learners._config
    if args.algos is None:
        args.algos = ["bc-rnn"] if args.tiny else ["bc-rnn", "bcq"]
    if args.seeds is None:
        args.seeds = 3 if args.tiny else 20  # tiny: a count that 2 and 4 devices do not divide
    counts = args.devices or ([1, len(jax.devices())] if args.tiny else _doubling(len(jax.devices())))
    print(f"devices: {len(jax.devices())} × {jax.devices()[0].device_kind}; measuring k = {counts}", file=sys.stderr)
    report = {"device": jax.devices()[0].device_kind, "visible_devices": len(jax.devices()),
              "backend": jax.default_backend(), "jax": jax.__version__, "tiny": args.tiny,
              "training": [], "evaluation": []}
    if "train" in args.parts:
        scale = TINY if args.tiny else PAPER
        Path(args.data_dir).mkdir(parents=True, exist_ok=True)
        path = _dataset(Path(args.data_dir), scale["demos"])
        for algo in args.algos:
            dataset = load_dataset(DataConfig(path), config_class(algo).needs_next_obs)
            for scaling in ("strong", "weak"):
                report["training"] += _train_rows(args, algo, path, dataset, scaling, counts)
    if "eval" in args.parts:
        for algo in args.algos:
            report["evaluation"] += _eval_rows(args, algo, counts)
    if args.out:
        report = _merge(Path(args.out), report)
    report["summary"] = _summary(report)
    if args.out:
        Path(args.out).write_text(json.dumps(report, indent=1) + "\n")
    print(_markdown(report))
    print(json.dumps(report["summary"], indent=1))


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--tiny", action="store_true", help="toy sizes on 4 fake CPU devices (BC-RNN only unless --algos)")
    p.add_argument("--devices", type=int, nargs="+", help="device counts k (default 1, 2, 4, ..., all; tiny: 1, 4)")
    p.add_argument("--parts", nargs="+", choices=["train", "eval"], default=["train", "eval"])
    p.add_argument("--algos", nargs="+", choices=["bc-rnn", "bcq"])
    p.add_argument("--seeds", type=int, help="training seeds (strong) or seeds per device (weak); default 20")
    p.add_argument("--epochs", type=int, default=3, help="timed training epochs after the warm-up epoch")
    p.add_argument("--data-dir", default="/tmp/mjx_tamp_bench", help="synthetic datasets (reused)")
    p.add_argument("--out", help="write (merge) the JSON report here")
    return p


def _doubling(n: int) -> list[int]:
    return sorted({*(2 ** i for i in range(n.bit_length()) if 2 ** i <= n), n})


def _train_rows(args, algo: str, path: str, dataset, scaling: str, counts: list[int]) -> list[dict]:
    rows, reference = [], None
    for k in counts:
        seeds = args.seeds * (k if scaling == "weak" else 1)
        row, result = _train(args, algo, path, dataset, seeds, k)
        reference = reference or result
        row |= {"scaling": scaling, **_state_diff(reference, result)}
        rows.append(row)
        print(json.dumps(row), file=sys.stderr, flush=True)
    return _efficiency(rows, "steps_per_s")


def _train(args, algo: str, path: str, dataset, seeds: int, k: int) -> tuple[dict, dict]:
    """Aggregate gradient steps/s of `seeds` seeds on k devices; the first `args.seeds` seeds' final
    losses and states."""
    config = _config(args, algo, path, seeds)
    parallel = data_parallel(k)
    progs = programs(config, dataset.action_dim, parallel)
    runners, data = progs.start(seed_keys(config), spec_of(dataset), dataset.data)
    tic = time.perf_counter()
    runners, metrics = progs.epoch(runners, data)
    jax.block_until_ready(metrics)
    first = time.perf_counter() - tic
    tic = time.perf_counter()
    for _ in range(args.epochs):
        runners, metrics = progs.epoch(runners, data)
    jax.block_until_ready(metrics)
    elapsed = time.perf_counter() - tic
    rate = seeds * config.steps_per_epoch * args.epochs / elapsed
    compared = min(seeds, args.seeds)  # weak scaling: the seeds that every k runs
    result = {"losses": np.stack([np.asarray(metrics[f"{s}/loss"])[:compared] for s in ("train", "valid")]),
              "state": jax.device_get(parallel.take(runners, compared).state)}
    row = {"algo": algo, "devices": k, "seeds": seeds, "seeds_per_device": parallel.padded(seeds) // k,
           "compile_and_first_epoch_s": round(first, 2), "epoch_s": round(elapsed / args.epochs, 4),
           "steps_per_s": round(rate, 1)}
    return row, result


def _state_diff(reference: dict, result: dict) -> dict:
    """How far the results of the seeds both runs hold are from the reference's."""
    losses = np.abs(result["losses"] - reference["losses"]) / np.abs(reference["losses"])
    leaves = zip(jax.tree.leaves(reference["state"]), jax.tree.leaves(result["state"]))
    pairs = [(np.asarray(a, float), np.asarray(b, float)) for a, b in leaves]
    state = max(np.linalg.norm(b - a) / max(np.linalg.norm(a), 1e-12) for a, b in pairs)
    return {"compared_seeds": len(reference["losses"][0]), "max_rel_loss_diff": float(losses.max()),
            "max_rel_state_diff": float(state),
            "bitwise_identical": bool(losses.max() == 0 and all(np.array_equal(a, b) for a, b in pairs))}


def _eval_rows(args, algo: str, counts: list[int]) -> list[dict]:
    scale = EVAL_TINY if args.tiny else EVAL_PAPER
    instances = reference_instances(scale["instances"], seed=0, horizon=scale["horizon"])
    env = MjxPushEnv(instances.scene())
    policy, params = learned_params(_config(args, algo, "", 1).algo, scale["seeds"] * scale["checkpoints"])
    params = jax.device_get(params)  # on the host, as `evaluate_run` loads checkpoints
    key = jax.random.PRNGKey(0)
    rows, reference = [], None
    for k in counts:
        parallel = data_parallel(k)
        group = checkpoints_per_call(scale["checkpoints"], scale["seeds"] * len(instances), k)
        chunk = parallel.padded(group * scale["seeds"])
        evaluate = make_evaluator(env, policy, scale["horizon"], parallel)
        batch = jax.tree.map(jnp.asarray, instances.push_instances())
        idx = np.minimum(np.arange(chunk), len(jax.tree.leaves(params)[0]) - 1)
        part = jax.tree.map(lambda x: x[idx], params)  # the argument types of every call below
        keys = jax.random.split(key, (chunk, len(instances)))
        tic = time.perf_counter()
        evaluate.lower(part, batch, keys).compile()
        compile_s = time.perf_counter() - tic
        tic = time.perf_counter()
        results = evaluate_policies(evaluate, policy, params, instances, key, chunk)
        seconds = time.perf_counter() - tic
        reference = reference or results
        episodes = results.reached.size
        row = {"algo": algo, "devices": k, "policies": len(results.reached), "instances": len(instances),
               "horizon": scale["horizon"], "policies_per_call": chunk, "episodes_per_device_per_call":
               chunk * len(instances) // k, "compile_s": round(compile_s, 1), "seconds": round(seconds, 2),
               "policy_steps_per_s": round(episodes * scale["horizon"] / seconds, 1),
               "physics_failures": int(results.failed.sum()),
               "success_mismatches": int((results.reached != reference.reached).sum()),
               "max_abs_distance_diff_m": float(np.abs(results.final_distance_m - reference.final_distance_m).max()),
               "bitwise_identical": all(np.array_equal(getattr(results, f), getattr(reference, f))
                                        for f in ("reached", "steps", "final_distance_m", "failed"))}
        rows.append(row)
        print(json.dumps(row), file=sys.stderr, flush=True)
    return _efficiency(rows, "policy_steps_per_s")


def _efficiency(rows: list[dict], rate: str) -> list[dict]:
    """Adds throughput_k / (k × throughput_1), relative to the first row (the fewest devices)."""
    base = rows[0][rate] / rows[0]["devices"]
    for r in rows:
        r["efficiency"] = round(r[rate] / (r["devices"] * base), 3)
    return rows


def _merge(path: Path, report: dict) -> dict:
    """`report` with the rows of `path` (same device kind) for the parts and learners it did not measure."""
    if not path.exists():
        return report
    old = json.loads(path.read_text())
    if old.get("device") != report["device"] or old.get("tiny") != report["tiny"]:
        return report
    for part in ("training", "evaluation"):
        measured = {r["algo"] for r in report[part]}
        rows = [r for r in old.get(part, []) if r["algo"] not in measured] + report[part]
        report[part] = sorted(rows, key=lambda r: (r["algo"], r.get("scaling", ""), r["devices"]))
    return report


def _summary(report: dict) -> dict:
    """Efficiency at the most devices measured, per workload, against the target."""
    out = {}
    for part, groups in (("training", ("algo", "scaling")), ("evaluation", ("algo",))):
        for r in report[part]:
            name = "/".join([part, *(str(r[g]) for g in groups)])
            if name not in out or r["devices"] > out[name]["devices"]:
                out[name] = {"devices": r["devices"], "efficiency": r["efficiency"],
                             "met": r["efficiency"] >= TARGET and r["devices"] == report["visible_devices"]}
    return out


def _markdown(report: dict) -> str:
    lines = [f"{report['visible_devices']} × {report['device']} ({report['backend']}), jax {report['jax']}", "",
             "| learner | workload | devices | seeds (per device) | epoch s | aggregate steps/s | efficiency "
             "| max rel. loss / state diff vs 1 device | compile + 1st epoch s |", "|---|---|---|---|---|---|---|---|---|"]
    lines += [f"| {r['algo']} | {r['scaling']} | {r['devices']} | {r['seeds']} ({r['seeds_per_device']}) | {r['epoch_s']} "
              f"| {r['steps_per_s']:,.0f} | {r['efficiency']:.0%} | {r['max_rel_loss_diff']:.1e} / "
              f"{r['max_rel_state_diff']:.1e} | {r['compile_and_first_epoch_s']} |" for r in report["training"]]
    lines += ["", "| policy | devices | rollouts | episodes per device and call | s | policy steps/s | efficiency "
              "| success mismatches / max distance diff m vs 1 device | compile s |", "|---|---|---|---|---|---|---|---|---|"]
    lines += [f"| {r['algo']} | {r['devices']} | {r['policies'] * r['instances']:,} | {r['episodes_per_device_per_call']:,} "
              f"| {r['seconds']} | {r['policy_steps_per_s']:,.0f} | {r['efficiency']:.0%} | {r['success_mismatches']} / "
              f"{r['max_abs_distance_diff_m']:.1e} | {r['compile_s']} |" for r in report["evaluation"]]
    return "\n".join(lines)


if __name__ == "__main__":
    main()
