"""Benchmark the JAX learners: aggregate gradient steps/s for 1, 20 and 60 vmapped seeds, and peak
device memory for 60 seeds on the 10k-demo dataset size.

Paper network sizes on synthetic data of the paper's size (1000 demos, ~83k transitions; 10,000
demos, ~830k). Each timed epoch is the training program as `mjx-tamp train` runs it: 100 gradient
steps in one lax.scan plus 10 validation batches. Memory is measured in a fresh process per
learner (jax device memory_stats, GPU only). `--tiny` runs the same code at toy sizes (CPU check).

    PYTHONPATH=$PWD python experiments/bench_learners.py --out bench_learners.json
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time
from pathlib import Path

import jax
import numpy as np

from experiments.device_memory import peak_memory_gib
from experiments.op_profile import moved_bytes, op_times
from learners import (DataConfig, Dataset, default_config, load_dataset, seed_keys, with_overrides,
                      write_synthetic)
from learners.registry import config_class
from learners.train import programs, spec_of

# robomimic 0.3.0 (PyTorch), paper MG settings, one H200 (facts.md §H) [gradient steps/s].
ROBOMIMIC_STEPS_PER_S = {"bc-rnn": 47.4, "bcq": 27.3}
# Experiment 1: 3 dataset sizes × 20 seeds × 2000 epochs × 100 steps, per learner.
SWEEP_STEPS = 3 * 20 * 2000 * 100
SWEEP_SEEDS = 20

PAPER = {"demos": 1000, "memory_demos": 10_000, "seeds": (1, 20, 60), "memory_seeds": 60, "epochs": 3}
TINY = {"demos": 20, "memory_demos": 40, "seeds": (1, 2, 3), "memory_seeds": 3, "epochs": 2}
TINY_NETS = {
    "bc-rnn": {"algo.hidden_dim": "16", "steps_per_epoch": "10", "valid_batches": "2"},
    "bcq": {"algo.critic_layers": "[16, 16]", "algo.vae_layers": "[16, 16]",
            "algo.actor_layers": "[16, 16]", "steps_per_epoch": "10", "valid_batches": "2"},
}


def main() -> None:
    args = _parser().parse_args()
    if args.matmul_precision:
        jax.config.update("jax_default_matmul_precision", args.matmul_precision)
    if args.memory_probe:
        print(json.dumps(_memory_probe(args)))
        return
    scale = TINY if args.tiny else PAPER
    data_dir = Path(args.data_dir)
    data_dir.mkdir(parents=True, exist_ok=True)
    data = _dataset(data_dir, scale["demos"])
    rows = []
    for algo in args.algos:
        dataset = load_dataset(DataConfig(data), config_class(algo).needs_next_obs)
        rows += [_throughput(args, algo, data, dataset, seeds, scale["epochs"])
                 for seeds in args.seeds or scale["seeds"]]
    memory = [] if args.no_memory else [
        _memory(args, algo, _dataset(data_dir, scale["memory_demos"]), scale["memory_seeds"])
        for algo in args.algos]
    report = {"device": str(jax.devices()[0].device_kind), "backend": jax.default_backend(),
              "jax": jax.__version__, "matmul_precision": args.matmul_precision or "default",
              "tiny": args.tiny, "throughput": rows, "memory": memory,
              "sweep_hours": _sweep_hours(rows)}
    print(_markdown(report))
    print(json.dumps(report, indent=2))
    if args.out:
        Path(args.out).write_text(json.dumps(report, indent=2) + "\n")


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--tiny", action="store_true", help="toy sizes, runs in about a minute on a CPU")
    p.add_argument("--algos", nargs="+", choices=["bc-rnn", "bcq"], default=["bc-rnn", "bcq"])
    p.add_argument("--data-dir", default="/tmp/mjx_tamp_bench", help="synthetic datasets (reused)")
    p.add_argument("--out", help="also write the JSON report here")
    p.add_argument("--no-memory", action="store_true", help="skip the 10k-demo memory measurement")
    p.add_argument("--scan", action="store_true", help="BC-RNN's LSTM time loop as lax.scan (default: unrolled)")
    p.add_argument("--profile", action="store_true", help="also profile one epoch: time per op (kernel)")
    p.add_argument("--moved-bytes", action="store_true",
                   help="also count the bytes one compiled epoch copies and transposes (op_profile.moved_bytes)")
    p.add_argument("--seeds", type=int, nargs="+", help="seed counts to time (default: 1 20 60, tiny 1 2 3)")
    p.add_argument("--matmul-precision",
                   choices=["default", "high", "highest", "bfloat16", "tensorfloat32", "float32"],
                   help="jax_default_matmul_precision (default: JAX's; TF32 on recent GPUs)")
    p.add_argument("--memory-probe", help=argparse.SUPPRESS)  # internal: ALGO for a child process
    p.add_argument("--probe-data", help=argparse.SUPPRESS)
    p.add_argument("--probe-seeds", type=int, help=argparse.SUPPRESS)
    return p


def _dataset(data_dir: Path, demos: int) -> str:
    path = data_dir / f"synthetic_{demos}.h5"
    if not path.exists():
        tic = time.perf_counter()
        total = write_synthetic(str(path), demos=demos, seed=0)
        print(f"wrote {path}: {demos} demos, {total} transitions in {time.perf_counter() - tic:.1f} s",
              file=sys.stderr)
    return str(path)


def _config(args, algo: str, data: str, seeds: int):
    config = default_config(algo, data, seeds=seeds)
    overrides = dict(TINY_NETS[algo]) if args.tiny else {}
    if args.scan and algo == "bc-rnn":
        overrides["algo.unroll"] = "false"
    return with_overrides(config, overrides)


def _compiled_epoch(config, dataset: Dataset):
    """(programs, compiled epoch, runners, data) for `config`, runners and data placed by
    `Programs.start`. Timing the compiled executable keeps any compile out of the timed epochs."""
    progs = programs(config, dataset.action_dim)
    runners, data = progs.start(seed_keys(config), spec_of(dataset), dataset.data)
    return progs, progs.epoch.lower(runners, data).compile(), runners, data


def _throughput(args, algo: str, path: str, dataset: Dataset, seeds: int, epochs: int) -> dict:
    """Aggregate gradient steps/s of `seeds` seeds on `dataset` (loaded from `path`)."""
    config = _config(args, algo, path, seeds)
    tic = time.perf_counter()
    progs, epoch, runners, data = _compiled_epoch(config, dataset)
    runners, metrics = epoch(runners, data)
    jax.block_until_ready(metrics)
    first = time.perf_counter() - tic
    tic = time.perf_counter()
    for _ in range(epochs):
        runners, metrics = epoch(runners, data)
    jax.block_until_ready(metrics)
    elapsed = time.perf_counter() - tic
    steps = seeds * config.steps_per_epoch * epochs
    rate = steps / elapsed
    params = sum(x.size for x in jax.tree.leaves(progs.learner.policy(runners.state))) // seeds
    row = {"algo": algo, "seeds": seeds, "transitions": dataset.transitions,
           "compile_and_first_epoch_s": round(first, 2), "epoch_s": round(elapsed / epochs, 4),
           "steps_per_s": round(rate, 1), "steps_per_s_per_seed": round(rate / seeds, 1),
           "vs_robomimic": round(rate / ROBOMIMIC_STEPS_PER_S[algo], 1),
           "policy_params_per_seed": int(params),
           "final_train_loss": float(np.mean(metrics["train/loss"]))}
    if args.profile or args.moved_bytes:
        hlo = epoch.as_text()
        if args.moved_bytes:
            row["moved_gb"] = {op: round(n / 1e9, 2) for op, n in moved_bytes(hlo).items()}
        if args.profile:  # one more epoch under the profiler: where its time goes
            row["profile"] = op_times(lambda: jax.block_until_ready(epoch(runners, data)), hlo_text=hlo)
    print(f"{algo} × {seeds} seeds: {rate:.0f} steps/s", file=sys.stderr)
    return row


def _memory(args, algo: str, data: str, seeds: int) -> dict:
    """Peak device memory of `seeds` seeds on `data`, measured in a fresh process."""
    cmd = [sys.executable, __file__, "--memory-probe", algo, "--probe-data", data,
           "--probe-seeds", str(seeds)]
    cmd += ["--tiny"] * args.tiny + ["--scan"] * args.scan
    cmd += ["--matmul-precision", args.matmul_precision] if args.matmul_precision else []
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def _memory_probe(args) -> dict:
    config = _config(args, args.memory_probe, args.probe_data, args.probe_seeds)
    dataset = load_dataset(config.data, config.algo.needs_next_obs)
    _, epoch, runners, data = _compiled_epoch(config, dataset)
    for _ in range(2):
        runners, metrics = epoch(runners, data)
    jax.block_until_ready(metrics)
    gib = lambda n: round(n / 2**30, 3)
    peak_gib = peak_memory_gib()
    return {"algo": args.memory_probe, "seeds": args.probe_seeds, "transitions": dataset.transitions,
            "dataset_gib": gib(sum(x.nbytes for x in jax.tree.leaves(dataset.data))),
            "train_state_gib": gib(sum(x.nbytes for x in jax.tree.leaves(runners))),
            "epoch_temp_gib": gib(epoch.memory_analysis().temp_size_in_bytes),
            "peak_gib": None if peak_gib is None else round(peak_gib, 3)}


def _sweep_hours(rows: list[dict]) -> dict:
    """Experiment 1's training time per learner at the 20-seed throughput (or the nearest seed count)."""
    out = {}
    for algo in {r["algo"] for r in rows}:
        best = min((r for r in rows if r["algo"] == algo), key=lambda r: abs(r["seeds"] - SWEEP_SEEDS))
        out[algo] = round(SWEEP_STEPS / best["steps_per_s"] / 3600, 2)
    out["total"] = round(sum(out.values()), 2)
    return out


def _markdown(report: dict) -> str:
    lines = [f"Device: {report['device']} ({report['backend']}), jax {report['jax']}, "
             f"matmul precision {report['matmul_precision']}", "",
             "| learner | seeds | aggregate steps/s | per seed | × robomimic (H200) | epoch [s] "
             "| compile + 1st epoch [s] |", "|---|---|---|---|---|---|---|"]
    for r in report["throughput"]:
        lines.append(f"| {r['algo']} | {r['seeds']} | {r['steps_per_s']:.0f} | {r['steps_per_s_per_seed']:.0f} "
                     f"| {r['vs_robomimic']} | {r['epoch_s']} | {r['compile_and_first_epoch_s']} |")
    if report["memory"]:
        lines += ["", "| learner | seeds | transitions | dataset [GiB] | train state [GiB] | "
                  "epoch temporaries [GiB] | peak in use [GiB] |", "|---|---|---|---|---|---|---|"]
        lines += [f"| {m['algo']} | {m['seeds']} | {m['transitions']} | {m['dataset_gib']} | "
                  f"{m['train_state_gib']} | {m['epoch_temp_gib']} | {m['peak_gib']} |"
                  for m in report["memory"]]
    lines += [f"\nOne compiled epoch of {r['algo']} × {r['seeds']} seeds copies {r['moved_gb']['copy']} GB and "
              f"transposes {r['moved_gb']['transpose']} GB" for r in report["throughput"] if "moved_gb" in r]
    for r in (r for r in report["throughput"] if "profile" in r):
        lines += ["", f"One epoch of {r['algo']} × {r['seeds']} seeds under the profiler: "
                  f"{r['profile']['total_ms']} ms of ops", "", "| op | ms | calls | share | JAX source |",
                  "|---|---|---|---|---|"]
        lines += [f"| {o['op'][:60]} | {o['ms']} | {o['calls']} | {o['share']:.1%} | {o['source'][-90:]} |"
                  for o in r["profile"]["ops"]]
    hours = report["sweep_hours"]
    lines += ["", "Experiment 1 training sweep (3 sizes × 20 seeds × 2000 epochs per learner) at these "
              "rates: " + ", ".join(f"{k} {v} h" for k, v in sorted(hours.items()))]
    return "\n".join(lines)


if __name__ == "__main__":
    main()
