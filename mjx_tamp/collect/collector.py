"""Collect push demonstrations: solve seeded TAMP problems, execute them, record the pushes.

Problem k (k = 0, 1, 2, ...) uses scene seed `seed * SEED_STRIDE + k`. Each finished problem is
written as its own small file `parts/<k>.npz` (atomically: temp file + rename), whatever its outcome
(a demo, unsolved, discarded), so a collector killed at any moment (SIGKILL included) resumes where it
stopped and never loses or repeats a demo. The dataset `demos.hdf5` is then built from the first
`demos` successful problems in k order, so the same seed and settings give the same dataset whatever
the number of workers or interruptions.
"""

from __future__ import annotations

import json
import os
import time
from dataclasses import asdict, dataclass
from multiprocessing import get_context
from pathlib import Path

import numpy as np
from tqdm import tqdm

from models import SceneConfig, build_scene
from mjx_tamp.collect.demo import MAX_STEPS, STILL_M, finalize
from mjx_tamp.env import task

SEED_STRIDE = 1_000_003
DATASET = "demos.hdf5"


@dataclass(frozen=True)
class CollectConfig:
    demos: int
    n_objects: int = 1
    seed: int = 0
    budget_s: float = 30.0  # TAMP budget per problem
    workers: int = 1


def collect(out_dir: str | Path, config: CollectConfig, progress: bool = True) -> dict:
    out = Path(out_dir)
    parts = out / "parts"
    parts.mkdir(parents=True, exist_ok=True)
    _check_config(out, config)
    start = time.perf_counter()
    done = {int(p.stem): p for p in parts.glob("*.npz")}
    bar = tqdm(total=config.demos, desc="demos", unit="demo", disable=not progress)
    new = 0

    def count_ok():
        return sum(1 for k in done if _status(done[k]) == "demo")

    bar.update(min(count_ok(), config.demos))
    ctx = get_context("spawn")
    with ctx.Pool(config.workers) as pool:
        k0 = 0
        while count_ok() < config.demos:
            todo = [k for k in range(k0, k0 + 4 * config.workers) if k not in done]
            k0 += 4 * config.workers
            for k, path in pool.imap_unordered(_solve_and_record, [(out, config, k) for k in todo]):
                done[k] = Path(path)
                new += 1
                if _status(done[k]) == "demo":
                    bar.update(1)
                elapsed = time.perf_counter() - start
                bar.set_postfix(demos_per_s=f"{count_ok() / max(elapsed, 1e-9):.2f}", **_rates(done))
    bar.close()
    return _merge(out, config, done, time.perf_counter() - start)


def _solve_and_record(args) -> tuple[int, str]:
    out, config, k = args
    from planners import build_problem, solve
    from planners.tiago.executor import Executor
    from mjx_tamp.collect.recorder import RecordingPush

    scene = build_scene(SceneConfig(n_objects=config.n_objects, n_pushable=1, seed=config.seed * SEED_STRIDE + k))
    plan = solve(build_problem(scene), budget_s=config.budget_s)
    record: dict = {"status": "unsolved", "solve_time_s": plan.solve_time_s}
    if plan.solved:
        recorder = RecordingPush(scene.table.top_z)
        result = Executor(scene, push_skill=lambda: recorder).run(plan)
        pushes = [(o, r) for o, r in zip(result.pushes, recorder.records) if o.goal_in_region]
        record["status"] = "no_push"
        if pushes:
            outcome, rec = pushes[-1]
            episode = finalize(np.array(rec["obs"]), np.array(rec["actions"]).reshape(-1, task.ACTION_DIM),
                               np.array(rec["states"]))
            record |= {"status": "demo" if episode else "discarded", "raw_steps": len(rec["actions"]),
                       "scripted_success": outcome.success, "tamp_goal": outcome.p_world_goal,
                       "task_success": result.task_success}
            if episode:
                record |= {f"ep_{key}": value for key, value in episode.items()}
    path = out / "parts" / f"{k:07d}.npz"
    tmp = path.with_name(path.stem + ".tmp.npz")
    np.savez(tmp, **{key: np.asarray(v) for key, v in record.items()})
    os.replace(tmp, path)
    return k, str(path)


def _status(path: Path) -> str:
    with np.load(path) as f:
        return str(f["status"])


def _rates(done: dict[int, Path]) -> dict:
    statuses = [_status(p) for p in done.values()]
    solved = sum(s != "unsolved" for s in statuses)
    return {"solve_rate": f"{solved / max(len(statuses), 1):.2f}"}


def _merge(out: Path, config: CollectConfig, done: dict[int, Path], elapsed_s: float) -> dict:
    from learners.writer import write_episodes

    episodes, attrs, scripted, statuses = [], [], [], []
    for k in sorted(done):
        with np.load(done[k]) as f:
            statuses.append(str(f["status"]))
            if statuses[-1] == "demo" and len(episodes) < config.demos:
                episodes.append({key[3:]: f[key] for key in f.files if key.startswith("ep_")})
                attrs.append({"tamp_goal": f["tamp_goal"], "scripted_success": bool(f["scripted_success"]),
                              "problem": k, "raw_steps": int(f["raw_steps"])})
            if "scripted_success" in f.files:
                scripted.append(bool(f["scripted_success"]))
    env_args = {"env_name": "MjxTampPush", "env_type": "mjx_tamp",
                "env_kwargs": {"scene": asdict(SceneConfig(n_objects=config.n_objects, n_pushable=1, seed=config.seed)),
                               "ctrl_dt_s": task.CTRL_DT_S, "max_dq_rad": task.MAX_DQ_RAD,
                               "reward": "dense: minus object-to-goal distance [m] at t+1 (relabeled goal)",
                               "prune": f"last step the object moved more than {STILL_M} m", "max_steps": MAX_STEPS,
                               "collect": asdict(config)}}
    path = out / DATASET
    transitions = write_episodes(path, episodes, env_args, seed=config.seed, demo_attrs=attrs)
    return {"demos": len(episodes), "transitions": transitions, "path": str(path),
            "demos_per_s": len(episodes) / max(elapsed_s, 1e-9),
            "problems": len(statuses), "solve_rate": sum(s != "unsolved" for s in statuses) / len(statuses),
            "scripted_success_rate": float(np.mean(scripted)) if scripted else 0.0,
            "discarded": statuses.count("discarded")}


def _check_config(out: Path, config: CollectConfig) -> None:
    """A folder belongs to one collection setting: resuming with other settings would mix datasets."""
    from mjx_tamp.errors import MjxTampError

    path = out / "collect_config.json"
    mine = {k: v for k, v in asdict(config).items() if k not in ("demos", "workers")}
    if path.exists():
        theirs = json.loads(path.read_text())
        if theirs != mine:
            raise MjxTampError(f"{out} was collected with {theirs}, not {mine}: use another --out or the same settings")
    else:
        path.write_text(json.dumps(mine))
