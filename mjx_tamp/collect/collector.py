"""Collect push demonstrations: solve seeded TAMP problems, execute them, record the final pushes.

Problem k (k = 0, 1, 2, ...) uses scene seed `seed * SEED_STRIDE + k`. Worker processes solve
problems and execute each plan in MuJoCo C up to its last push into the region (problem.py); the
push itself runs on the chosen backend (push.py):
- `mujoco`: in the worker, on MuJoCo C;
- `mjx`: in this process, in padded batches of `mjx_batch` pushes on MJX (mjx_push.py, one compiled
  program), on a device thread while the workers go on solving.
Each finished problem is written as its own small file `parts/<k>.npz` (parts.py), whatever its
outcome (a demo, unsolved, discarded, pushed off the table), so a collector killed at any moment
(SIGKILL included) resumes where it stopped and never loses or repeats a demo. The dataset `demos.hdf5` is then built
from the first `demos` successful problems in k order, and collection stops only once every problem
before them has finished, so the same seed and settings give the same dataset whatever the number of
workers or interruptions.
"""

from __future__ import annotations

import json
import os
import time
from collections.abc import Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, ThreadPoolExecutor, wait
from dataclasses import asdict, dataclass
from multiprocessing import get_context
from pathlib import Path

from tqdm import tqdm

from models import SceneConfig, build_scene
from mjx_tamp.collect.demo import MAX_STEPS, STILL_M
from mjx_tamp.collect.parts import finished_parts, part_status, write_part
from mjx_tamp.collect.problem import scene_config
from mjx_tamp.env import task
from mjx_tamp.errors import MjxTampError

DATASET = "demos.hdf5"
BACKENDS = ("mujoco", "mjx")


@dataclass(frozen=True)
class CollectConfig:
    demos: int
    n_objects: int = 1
    seed: int = 0
    budget_s: float = 30.0  # TAMP budget per problem
    workers: int = 1
    backend: str = "mujoco"  # where the recorded pushes run: "mujoco" (C, in the workers) or "mjx"
    mjx_batch: int = 256  # pushes per MJX program call (padded)
    # A stream instance whose first N calls all failed is given up (planners.solver): a block that no
    # base can push anywhere otherwise costs the whole budget. None: never (the paper's solver).
    give_up_after: int | None = 50


def collect(out_dir: str | Path, config: CollectConfig, progress: bool = True) -> dict:
    """Collect until `config.demos` demos exist in `out_dir`, then write `out_dir/demos.hdf5`."""
    _validate(config)
    out = Path(out_dir)
    (out / "parts").mkdir(parents=True, exist_ok=True)
    _check_config(out, config)
    start = time.perf_counter()
    done = {k: part_status(p) for k, p in finished_parts(out).items()}
    with tqdm(total=config.demos, desc="demos", unit="demo", disable=not progress) as bar:
        dispatch = _Dispatch(out, config, done, bar)
        dispatch.run()
    stats = _merge(out, config, time.perf_counter() - start)
    if dispatch.runner is not None:
        stats |= {f"mjx_{key}": value for key, value in dispatch.runner.timing.items()}
    return stats


def _worker_init() -> None:
    """Workers never use an accelerator: keep JAX (imported with the env package) off the GPU."""
    os.environ["JAX_PLATFORMS"] = "cpu"


def _work(out: Path, config: CollectConfig, k: int):
    """In a worker: problem k up to its final push. Writes the part unless the push is left to MJX;
    returns (k, status, None) or (k, fields so far, PushStart)."""
    from mjx_tamp.collect.memory import worker_memory
    from mjx_tamp.collect.problem import prepare
    from mjx_tamp.collect.push import part_fields, run_push_mujoco

    prepared = prepare(config.n_objects, config.seed, k, config.budget_s, config.give_up_after)
    fields = prepared.fields
    if prepared.start is not None:
        if config.backend == "mjx":
            return k, fields | worker_memory(), prepared.start
        fields |= part_fields(prepared.scene, prepared.start, run_push_mujoco(prepared.scene, prepared.start))
    write_part(out, k, fields | worker_memory())
    return k, fields["status"], None


class _Dispatch:
    """Keeps 2 problems per worker in flight, in increasing k, until the first `demos` demos and
    every problem before them are finished; with MJX, batches the pushes on a device thread."""

    def __init__(self, out: Path, config: CollectConfig, done: dict[int, str], bar: tqdm):
        self.out, self.config, self.done, self.bar = out, config, done, bar
        self.in_flight: dict[Future, int] = {}
        self.pending: list[tuple[int, dict, object]] = []  # (k, fields, PushStart) waiting for MJX
        self.device_job: Future | None = None
        self.on_device = 0  # pushes in the running MJX batch
        self.next_k = 0
        self.demos_before_next = 0  # demos among finished problems k < next_k
        self.frontier = 0  # the first unfinished problem
        self.demos_before_frontier = 0
        self.solved = sum(s != "unsolved" for s in done.values())
        self.runner = None
        self.start = time.perf_counter()
        self.bar.update(min(sum(s == "demo" for s in done.values()), config.demos))

    def run(self) -> None:
        self._advance_frontier()
        if self.demos_before_frontier >= self.config.demos:
            return  # all there already (a re-run): no workers, no MJX compile
        with ProcessPoolExecutor(self.config.workers, mp_context=get_context("spawn"), initializer=_worker_init) as pool, \
                ThreadPoolExecutor(1, thread_name_prefix="mjx") as device:
            if self.config.backend == "mjx":
                self.runner = _mjx_runner(self.config)
                self.device_job = device.submit(self.runner.compile)  # compiles while the workers solve
            while self.demos_before_frontier < self.config.demos:
                self._submit(pool)
                self._flush(device)
                for future in wait([*self.in_flight, *filter(None, [self.device_job])], return_when=FIRST_COMPLETED).done:
                    self._finish(future)
            for future in self.in_flight:
                future.cancel()  # not needed; the running ones still write their parts

    def _submit(self, pool: ProcessPoolExecutor) -> None:
        window = 2 * self.config.workers
        while len(self.in_flight) < window:
            while self.next_k in self.done:
                self.demos_before_next += self.done[self.next_k] == "demo"
                self.next_k += 1
            possible = self.demos_before_next + len(self.in_flight) + len(self.pending) + self.on_device
            if possible >= self.config.demos:
                return
            self.in_flight[pool.submit(_work, self.out, self.config, self.next_k)] = self.next_k
            self.next_k += 1

    def _flush(self, device: ThreadPoolExecutor) -> None:
        """Start an MJX batch when one is full, or when nothing else could fill it."""
        if self.device_job is not None or not self.pending:
            return
        if len(self.pending) >= self.config.mjx_batch or not self.in_flight:
            self.pending.sort(key=lambda p: p[0])
            batch, self.pending = self.pending[:self.config.mjx_batch], self.pending[self.config.mjx_batch:]
            self.on_device = len(batch)
            self.device_job = device.submit(self._run_on_device, batch)

    def _run_on_device(self, batch: list) -> list[tuple[int, str]]:
        from mjx_tamp.collect.push import part_fields

        records = self.runner.run([start for _, _, start in batch])
        finished = []
        for (k, fields, start), record in zip(batch, records):
            fields = fields | part_fields(self.runner.scene, start, record)
            write_part(self.out, k, fields)
            finished.append((k, fields["status"]))
        return finished

    def _finish(self, future: Future) -> None:
        if future is self.device_job:
            self.device_job, self.on_device = None, 0
            for k, status in future.result() or []:
                self._done(k, status)
            return
        k, status_or_fields, start = future.result()
        del self.in_flight[future]
        if start is None:
            self._done(k, status_or_fields)
        else:
            self.pending.append((k, status_or_fields, start))

    def _done(self, k: int, status: str) -> None:
        self.done[k] = status
        self.solved += status != "unsolved"
        if k < self.next_k:
            self.demos_before_next += status == "demo"
        if status == "demo" and self.bar.n < self.config.demos:
            self.bar.update(1)
        self._advance_frontier()
        elapsed = time.perf_counter() - self.start
        self.bar.set_postfix(demos_per_s=f"{self.bar.n / max(elapsed, 1e-9):.2f}",
                             solve_rate=f"{self.solved / len(self.done):.2f}")

    def _advance_frontier(self) -> None:
        while self.frontier in self.done:
            self.demos_before_frontier += self.done[self.frontier] == "demo"
            self.frontier += 1


def _mjx_runner(config: CollectConfig):
    from mjx_tamp.collect.mjx_push import MjxPushRunner

    scene = build_scene(scene_config(config.n_objects, config.seed, 0))  # every problem's layout
    return MjxPushRunner(scene, scene.objects[0].name, config.mjx_batch)


def _merge(out: Path, config: CollectConfig, elapsed_s: float) -> dict:
    """Write the dataset from the first `config.demos` demos. Its statistics count the problems up to
    the last of them: parts after it (a larger earlier collection in the folder, or problems that
    other workers finished meanwhile) are neither in the dataset nor in its statistics."""
    import numpy as np

    from learners.writer import write_episodes
    from mjx_tamp.collect.memory import peak_resident_mb

    demo_parts, attrs, scripted, statuses = [], [], [], []
    for k, path in sorted(finished_parts(out).items()):
        if len(demo_parts) == config.demos:
            break
        with np.load(path) as f:  # reads only the members asked for
            statuses.append(str(f["status"]))
            if statuses[-1] == "demo":
                demo_parts.append(path)
                attrs.append({"tamp_goal": f["tamp_goal"], "scripted_success": bool(f["scripted_success"]),
                              "problem": k, "raw_steps": int(f["raw_steps"])})
            if "scripted_success" in f.files:
                scripted.append(bool(f["scripted_success"]))
    episodes = _PartEpisodes(demo_parts)
    env_args = {"env_name": "MjxTampPush", "env_type": "mjx_tamp",
                "env_kwargs": {"scene": asdict(SceneConfig(n_objects=config.n_objects, n_pushable=1, seed=config.seed)),
                               "ctrl_dt_s": task.CTRL_DT_S, "max_dq_rad": task.MAX_DQ_RAD,
                               "reward": "dense: minus object-to-goal distance [m] at t+1 (relabeled goal)",
                               "prune": f"last step the object moved more than {STILL_M} m", "max_steps": MAX_STEPS,
                               "collect": asdict(config)}}
    path = out / DATASET
    transitions = write_episodes(path, episodes, env_args, seed=config.seed, demo_attrs=attrs)
    return {"demos": len(episodes), "transitions": transitions, "path": str(path),
            "demos_per_s": len(episodes) / max(elapsed_s, 1e-9), "backend": config.backend,
            "problems": len(statuses), "solve_rate": sum(s != "unsolved" for s in statuses) / len(statuses),
            "scripted_success_rate": float(np.mean(scripted)) if scripted else 0.0,
            "discarded": statuses.count("discarded"), "diverged": statuses.count("diverged"),
            "off_table": statuses.count("off_table"),
            "collector_peak_rss_mb": peak_resident_mb(), "collector_cpu_s": time.process_time()}


class _PartEpisodes(Sequence):
    """The episodes of demo part files, each loaded when asked for (memory stays flat at merge)."""

    def __init__(self, paths: list[Path]):
        self.paths = paths

    def __len__(self) -> int:
        return len(self.paths)

    def __getitem__(self, i: int) -> dict:
        import numpy as np

        with np.load(self.paths[i]) as f:
            return {key[3:]: f[key] for key in f.files if key.startswith("ep_")}


def _validate(config: CollectConfig) -> None:
    if min(config.demos, config.workers, config.mjx_batch, 1 if config.give_up_after is None else config.give_up_after) < 1:
        raise MjxTampError(f"demos, workers, mjx_batch and give_up_after must be >= 1, got {config.demos}, "
                           f"{config.workers}, {config.mjx_batch}, {config.give_up_after}")
    if config.backend not in BACKENDS:
        raise MjxTampError(f"backend must be one of {BACKENDS}, got {config.backend!r}")


def _check_config(out: Path, config: CollectConfig) -> None:
    """A folder belongs to one collection setting: resuming with other settings would mix datasets.
    The MJX batch size is one of them (float32 rounding differs between program shapes, and pushes
    are chaotic enough for a block to end centimetres apart); a push's place in its batch is not."""
    path = out / "collect_config.json"
    ignored = ("demos", "workers") + (("mjx_batch",) if config.backend == "mujoco" else ())
    mine = {k: v for k, v in asdict(config).items() if k not in ignored}
    if path.exists():
        theirs = json.loads(path.read_text())
        if theirs != mine:
            raise MjxTampError(f"{out} was collected with {theirs}, not {mine}: use another --out or the same settings")
    else:
        path.write_text(json.dumps(mine))
