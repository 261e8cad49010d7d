"""Throughput of online TQC + HER training on MJX: interactions/s of the whole training round.

    python -m experiments.bench_tqc                # GPU: the issue's settings, 1 and 3 seeds in one program
    python -m experiments.bench_tqc --tiny         # CPU smoke run (seconds after compiling)

Each configuration compiles the training round (mjx_tamp.online.program) once, fills the buffer with
one round of random actions, then times `--rounds` learning rounds (every env: one 100-step episode,
`updates_per_step` gradient steps of batch 2048 after each control step) and one checkpoint save
(learner states plus the resume carry with its 1M-transition buffers). A second program without
updates times collection alone, so the cost of one gradient step follows and the time of a 1M-
interaction run is projected for other update-to-data ratios too. Instances: planner-free reference
push starts (the physics cost of TAMP starts is the same).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import tempfile
import time
from pathlib import Path

import jax
import jax.numpy as jnp

from experiments.device_memory import peak_memory_gib
from learners.checkpoint import Checkpoints
from mjx_tamp.evaluate.instances import reference_instances
from mjx_tamp.online.config import OnlineConfig, with_overrides
from mjx_tamp.online.train import push_programs

RUN_INTERACTIONS = 1_000_000  # per seed
TINY = {"envs": "2", "horizon": "5", "updates_per_step": "2", "tqc.hidden": "[32]", "tqc.batch_size": "16",
        "her.buffer_size": "200", "checkpoint_every": "2"}
PROJECTED_UTD = (0.1, 0.25, 0.5, 1.0)


def time_rounds(config: OnlineConfig, rounds: int, save_dir: Path | None) -> dict:
    progs = push_programs(config)
    runners = progs.init_runners(config)
    start = time.perf_counter()
    compiled = progs.round.lower(runners, jnp.bool_(False)).compile()
    record = {"compile_s": time.perf_counter() - start}
    runners, _ = compiled(runners, jnp.bool_(False))  # random actions: fills the buffer
    jax.block_until_ready(runners)
    start = time.perf_counter()
    for _ in range(rounds):
        runners, metrics = compiled(runners, jnp.bool_(True))
    jax.block_until_ready(runners)
    seconds = (time.perf_counter() - start) / rounds
    record |= {"round_s": seconds, "interactions_per_s": config.seeds * config.envs * config.horizon / seconds,
               "failed_envs": int(jax.device_get(metrics["failed"]).sum())}
    if save_dir is not None:
        record["checkpoint_s"] = _time_save(save_dir, runners)
    if (peak_gib := peak_memory_gib()) is not None:
        record["peak_gpu_memory_gib"] = peak_gib
    return record


def _time_save(directory: Path, runners) -> float:
    """Seconds to write one checkpoint of the learner states and one of the whole carry."""
    start = time.perf_counter()
    for name, tree in (("checkpoints", runners.learner), ("resume", runners)):
        ckpts = Checkpoints(directory / name)
        ckpts.save(1, tree, {})
        ckpts.close()
    return time.perf_counter() - start


def bench(config: OnlineConfig, rounds: int, save_dir: Path) -> dict:
    full = time_rounds(config, rounds, save_dir)
    collect = time_rounds(dataclasses.replace(config, updates_per_step=0), rounds, None)
    vector_steps = config.horizon
    per_update_s = (full["round_s"] - collect["round_s"]) / (config.updates_per_step * vector_steps)
    per_vector_step_s = collect["round_s"] / vector_steps
    checkpoints = RUN_INTERACTIONS // config.horizon // config.checkpoint_every
    save_s = checkpoints * full["checkpoint_s"]

    def run_minutes(utd: float) -> float:
        steps = RUN_INTERACTIONS / config.envs
        return (steps * per_vector_step_s + RUN_INTERACTIONS * utd * per_update_s + save_s) / 60

    return {
        "seeds": config.seeds, "envs_per_seed": config.envs, "updates_per_step": config.updates_per_step,
        "update_to_data": config.update_to_data, "batch_size": config.tqc.batch_size,
        "full": full, "collect_only": collect,
        "gradient_step_ms": 1e3 * per_update_s, "collect_step_ms": 1e3 * per_vector_step_s,
        "run_minutes_measured": (RUN_INTERACTIONS / (full["interactions_per_s"] / config.seeds) + save_s) / 60,
        "run_minutes_projected": {str(u): run_minutes(u) for u in PROJECTED_UTD},
    }


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tiny", action="store_true", help="tiny networks and envs, for a CPU")
    parser.add_argument("--seeds", type=int, nargs="*", default=[1, 3], help="seeds per program")
    parser.add_argument("--set", action="append", default=[], metavar="FIELD=JSON",
                        help="override an OnlineConfig field, e.g. --set envs=250 --set updates_per_step=62")
    parser.add_argument("--rounds", type=int, default=2, help="timed learning rounds per configuration")
    parser.add_argument("--out", help="write the records as JSON here")
    args = parser.parse_args(argv)
    if args.tiny:
        args.seeds, args.rounds = [1], 1
    overrides = {**(TINY if args.tiny else {}), **dict(kv.split("=", 1) for kv in args.set)}
    work = Path(tempfile.mkdtemp(prefix="bench_tqc_"))
    path = reference_instances(8 if args.tiny else 100, seed=0).save(work / "instances.npz")
    device = jax.devices()[0].device_kind
    records = []
    for seeds in args.seeds:
        config = with_overrides(OnlineConfig(instances=str(path), seeds=seeds), overrides)
        record = bench(config, args.rounds, work / f"ckpt_{seeds}")
        records.append(record)
        print(json.dumps(record), flush=True)

    print(f"\ndevice: {device}; {config.horizon}-step episodes, batch {config.tqc.batch_size}, "
          f"nets {list(config.tqc.hidden)}; minutes for {RUN_INTERACTIONS:,} interactions per seed")
    utds = " | ".join(f"UTD {u}" for u in PROJECTED_UTD)
    print(f"| seeds | envs/seed | UTD | interactions/s (all seeds) | gradient step ms | collect step ms | "
          f"compile s | measured min | {utds} |")
    print("|---|---|---|---|---|---|---|---|" + "---|" * len(PROJECTED_UTD))
    for r in records:
        projected = " | ".join(f"{r['run_minutes_projected'][str(u)]:.1f}" for u in PROJECTED_UTD)
        print(f"| {r['seeds']} | {r['envs_per_seed']} | {r['update_to_data']:.3g} | {r['full']['interactions_per_s']:,.0f} | "
              f"{r['gradient_step_ms']:.2f} | {r['collect_step_ms']:.1f} | {r['full']['compile_s']:.0f} | "
              f"{r['run_minutes_measured']:.1f} | {projected} |")
    if args.out:
        Path(args.out).write_text(json.dumps({"device": device, "records": records}, indent=1) + "\n")


if __name__ == "__main__":
    main()
