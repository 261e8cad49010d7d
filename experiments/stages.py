"""The stages every experiment is built from, each resumable: a stage whose output exists is not redone.

Layout of an experiment folder (one scale per folder):

    scale.json                      the resolved scale
    collect/                        one demonstration collection (parts/ of every problem; resumable)
    data/demos_<N>.hdf5             its first N demos (robomimic layout), with demos_<N>.json statistics
    instances/eval_<k>obj.npz       evaluation push starts from k-object TAMP problems
    instances/train_1obj.npz        TQC's training starts (other problems than evaluation's)
    runs/<algo>_<N>/                training runs (config.json, losses.csv, checkpoints/)
    runs/tqc/                       the online baseline
    eval/<run>__<instances>.npz     success of every checkpoint × seed × instance (+ CSV/JSON beside)

Trained configurations are named as in the paper (IL100, ORL1k, ..., TQC). A workspace may be told which
of them this call may train (`runs`); every other one is used as far as the folder holds it: its
finished run, or else its cached evaluations (e.g. `eval/` brought back from a GPU machine without the
checkpoints). Data, instances and the scripted baseline are made whenever they are needed.
"""

from __future__ import annotations

import csv
import json
import os
import shutil
import time
from collections.abc import Collection
from contextlib import contextmanager
from pathlib import Path

import numpy as np

from experiments.scales import Scale, collect_workers
from mjx_tamp.errors import MjxTampError

LEARNERS = (("bc-rnn", "IL"), ("bcq", "ORL"))
TQC = "TQC"


def size_label(n: int) -> str:
    return f"{n // 1000}k" if n >= 1000 and n % 1000 == 0 else str(n)


def config_name(algo: str, n_demos: int) -> str:
    """The paper's name of `algo` trained on `n_demos` demos: IL100, ORL1k, ..."""
    return f"{dict(LEARNERS)[algo]}{size_label(n_demos)}"


def offline_configs(scale: Scale) -> dict[str, tuple[str, int]]:
    """name → (algo, demos) of every offline configuration of the scale's experiments."""
    sizes = sorted({*scale.demo_sizes, scale.exp3_demos})
    return {config_name(algo, n): (algo, n) for algo, _ in LEARNERS for n in sizes}


def config_names(scale: Scale) -> list[str]:
    """Every trained configuration of the scale's experiments."""
    return [*offline_configs(scale), TQC]


class Workspace:
    """An experiment folder for one scale; every method returns its stage's output, making it if missing.

    `runs`: the configurations (config_names) this call may train; None: all of them.
    """

    def __init__(self, root: str | Path, scale: Scale, progress: bool = True, runs: Collection[str] | None = None):
        self.root = Path(root)
        self.scale = scale
        self.progress = progress
        if runs is not None and (unknown := set(runs) - set(config_names(scale))):
            raise MjxTampError(f"no configuration {', '.join(sorted(unknown))} at scale {scale.name!r}; "
                               f"its configurations: {', '.join(config_names(scale))}")
        self.runs = None if runs is None else frozenset(runs)
        self.root.mkdir(parents=True, exist_ok=True)
        self._claim()
        _use_compilation_cache(self.root / ".jax_cache")

    def may_train(self, name: str) -> bool:
        return self.runs is None or name in self.runs

    @contextmanager
    def _timed(self, stage: str):
        """Append the stage's wall time to timings.jsonl (only for work done, not for cached outputs)."""
        start = time.perf_counter()
        yield
        with open(self.root / "timings.jsonl", "a") as f:
            f.write(json.dumps({"stage": stage, "seconds": round(time.perf_counter() - start, 2)}) + "\n")

    def _claim(self) -> None:
        path = self.root / "scale.json"
        mine = self.scale.to_json()
        if path.exists():
            theirs = json.loads(path.read_text())
            if theirs != json.loads(json.dumps(mine)):
                raise MjxTampError(f"{self.root} holds experiments of scale {theirs.get('name')!r} with other "
                                   f"settings; use another --out for scale {self.scale.name!r}")
        else:
            path.write_text(json.dumps(mine, indent=2) + "\n")

    # -- data ---------------------------------------------------------------------------------
    def demos(self, n: int) -> Path:
        """The first `n` demos of the collection (collecting more problems when needed). A folder that
        holds them needs no TAMP stack (OMPL, mink, Fast Downward), e.g. on a GPU machine it was carried to."""
        path = self.root / "data" / f"demos_{n}.hdf5"
        if path.exists():
            return path
        from mjx_tamp.collect.collector import DATASET, CollectConfig, collect

        s = self.scale
        config = CollectConfig(demos=n, n_objects=1, seed=s.collect_seed, budget_s=s.budget_s,
                               workers=min(collect_workers(), n))
        with self._timed(f"collect {n} demos ({config.workers} workers)"):
            stats = collect(self.root / "collect", config, progress=self.progress)
        path.parent.mkdir(exist_ok=True)
        _copy_atomic(self.root / "collect" / DATASET, path)
        path.with_suffix(".json").write_text(json.dumps(stats, indent=2) + "\n")
        return path

    def demo_stats(self, n: int) -> dict:
        """Collection statistics of the first `n` demos (kept when the HDF5 file is not)."""
        path = self.root / "data" / f"demos_{n}.json"
        if not path.exists():
            self.demos(n)
        return json.loads(path.read_text())

    def instances(self, n_objects: int, purpose: str = "eval") -> Path:
        """Push starts from `n_objects`-block TAMP problems; TQC trains on other problems ('train')."""
        path = self.root / "instances" / f"{purpose}_{n_objects}obj.npz"
        if path.exists():
            return path
        from mjx_tamp.evaluate.tamp_instances import tamp_instances

        s = self.scale
        seed = {"eval": s.instance_seed, "train": s.instance_seed + 1}[purpose]
        with self._timed(f"instances {purpose} {n_objects} objects"):
            instances = tamp_instances(s.instances, n_objects, seed=seed, budget_s=s.budget_s, progress=self.progress,
                                       workers=min(collect_workers(), s.instances))
        path.parent.mkdir(exist_ok=True)
        return instances.save(path)

    # -- training -----------------------------------------------------------------------------
    def run(self, algo: str, n_demos: int) -> Path:
        """`algo` ("bc-rnn" or "bcq") trained on the first `n_demos` demos (resumes an unfinished run)."""
        from learners import default_config, fit, with_overrides

        s = self.scale
        out = self._run_dir(algo, n_demos)
        config = default_config(algo, str(self.demos(n_demos).resolve()), seeds=s.seeds, epochs=s.epochs,
                                checkpoint_every=s.checkpoint_every, steps_per_epoch=s.steps_per_epoch)
        config = with_overrides(config, s.learner_overrides.get(algo, {}))
        if not _finished(out, config.epochs):
            with self._timed(f"train {algo} {n_demos} demos"):
                fit(config, out, progress=self.progress)
        return out

    def trained(self, algo: str, n_demos: int) -> Path | None:
        """The finished run of `algo` on `n_demos` demos: trained here if this call may, else only if the
        folder holds it finished (None otherwise)."""
        if self.may_train(config_name(algo, n_demos)) or _finished(self._run_dir(algo, n_demos), self.scale.epochs):
            return self.run(algo, n_demos)
        return None

    def learned(self, algo: str, n_demos: int, instances_path: Path, epochs: list[int] | None = None):
        """Every checkpoint (or `epochs`) × seed of `algo` on `n_demos` demos, on the instances: from its run
        (Workspace.trained), else from the folder's cached evaluation; None when neither exists."""
        run_dir = self.trained(algo, n_demos)
        if run_dir is not None:
            return self.evaluation(run_dir, instances_path, epochs)
        return self._cached(_eval_name(self._run_dir(algo, n_demos), instances_path), epochs)

    def tqc(self, instances_path: Path):
        """(evaluation of every TQC checkpoint on the instances, its run folder), from the run when this
        call may train it or the folder holds it finished, else from the cached evaluation beside the
        run's config.json and metrics.csv; None when neither exists."""
        run_dir = self._tqc_dir
        if self.may_train(TQC) or _finished(run_dir, self.scale.tqc_episodes):
            return self.evaluation(self.tqc_run(), instances_path), run_dir
        cached = self._cached(_eval_name(run_dir, instances_path))
        if cached is None or not (run_dir / "config.json").exists() or not (run_dir / "metrics.csv").exists():
            return None
        return cached, run_dir

    def _run_dir(self, algo: str, n_demos: int) -> Path:
        return self.root / "runs" / f"{algo}_{n_demos}"

    @property
    def _tqc_dir(self) -> Path:
        return self.root / "runs" / "tqc"

    def tqc_run(self) -> Path:
        """Online TQC + HER from TAMP training starts (resumes an unfinished run)."""
        from mjx_tamp.online.config import OnlineConfig, with_overrides
        from mjx_tamp.online.train import train_online

        s = self.scale
        out = self._tqc_dir
        fields = {"seeds": str(s.tqc_seeds), "episodes": str(s.tqc_episodes),
                  "checkpoint_every": str(s.tqc_checkpoint_every)}
        config = with_overrides(OnlineConfig(instances=str(self.instances(1, "train").resolve())),
                                {**s.tqc_overrides, **fields})
        if not _finished(out, config.episodes):
            with self._timed("train tqc"):
                train_online(config, out, progress=self.progress)
        return out

    # -- evaluation ---------------------------------------------------------------------------
    def evaluation(self, run_dir: Path, instances_path: Path, epochs: list[int] | None = None):
        """Every checkpoint (or `epochs`) × seed of `run_dir` on the instances (MJX). Each program call's
        checkpoints are stored as soon as they are done, so a killed evaluation resumes with the rest."""
        from mjx_tamp.evaluate.instances import load_instances
        from mjx_tamp.evaluate.run import checkpoint_epochs, evaluate_run

        wanted = checkpoint_epochs(run_dir) if epochs is None else list(epochs)
        name = _eval_name(run_dir, instances_path)
        stored = self._cached(name)
        missing = [e for e in wanted if stored is None or e not in stored.epochs]
        if missing:
            with self._timed(f"evaluate {name} ({len(missing)} checkpoints)"):
                evaluate_run(run_dir, load_instances(instances_path), epochs=missing,
                             on_part=lambda part: self._store_part(name, part))
        return self._cached(name, wanted)

    def scripted(self, instances_path: Path):
        """The scripted push (open loop) on the instances."""
        from mjx_tamp.evaluate.instances import load_instances
        from mjx_tamp.evaluate.run import evaluate_scripted

        name = f"scripted__{instances_path.stem}"
        cached = self._cached(name, [0])
        if cached is not None:
            return cached
        with self._timed(f"evaluate {name}"):
            return self._store(name, evaluate_scripted(load_instances(instances_path)))

    def _cached(self, name: str, epochs: list[int] | None = None):
        """The stored evaluation `name` at `epochs` (None: all it holds); None if it lacks any."""
        from mjx_tamp.evaluate.results import RESULT_FIELDS, Evaluation

        path = self.root / "eval" / f"{name}.npz"
        if not path.exists():
            return None
        with np.load(path) as f:
            have = [int(e) for e in f["epochs"]]
            epochs = have if epochs is None else epochs
            if not set(epochs) <= set(have):
                return None
            idx = [have.index(e) for e in epochs]
            return Evaluation(str(f["policy"]), list(epochs), **{k: f[k][idx] for k in RESULT_FIELDS})

    def follow(self, names: Collection[str], group: int, poll_s: float = 10.0, wait=time.sleep) -> dict:
        """Evaluate on the 1-object instances the checkpoints of the configurations `names` (offline ones
        or TQC) while other processes train them in this folder, `group` checkpoints per program call,
        until each run's last checkpoint is evaluated; `wait(poll_s)` between looks. Returns name → its
        evaluation."""
        from mjx_tamp.evaluate.run import checkpoint_epochs

        s = self.scale
        followable = {name: (self._run_dir(*config), s.epochs) for name, config in offline_configs(s).items()}
        followable[TQC] = (self._tqc_dir, s.tqc_episodes)
        if unknown := set(names) - set(followable):
            raise MjxTampError(f"cannot follow {', '.join(sorted(unknown))}: --follow takes configurations of "
                               f"scale {s.name!r}: {', '.join(followable)}")
        if group < 1:
            raise MjxTampError(f"checkpoints per evaluation call must be at least 1, got {group}")
        instances = self.instances(1)
        runs = {name: followable[name] for name in names}
        pending = dict(runs)
        while pending:
            evaluated = False
            for name, (run_dir, last) in list(pending.items()):
                saved = checkpoint_epochs(run_dir) if (run_dir / "checkpoints").is_dir() else []
                finished = last in saved  # from the same listing: one look per run and round
                stored = self._cached(_eval_name(run_dir, instances))
                missing = [e for e in saved if stored is None or e not in stored.epochs]
                if finished and not missing:
                    del pending[name]
                elif len(missing) >= group or (finished and missing):
                    self.evaluation(run_dir, instances, missing if finished else missing[:group])
                    evaluated = True
            if pending and not evaluated:
                wait(poll_s)
        return {name: self._cached(_eval_name(run_dir, instances)) for name, (run_dir, _) in runs.items()}

    def _store_part(self, name: str, part) -> None:
        """Store `part` merged with what eval/<name> holds already (under a lock: a follower and the
        trainer may store parts of one evaluation at once)."""
        import fcntl

        (self.root / "eval").mkdir(exist_ok=True)
        with open(self.root / "eval" / ".lock", "w") as lock:
            fcntl.flock(lock, fcntl.LOCK_EX)
            stored = self._cached(name)
            self._store(name, part if stored is None else stored.merged(part))

    def _store(self, name: str, evaluation):
        from mjx_tamp.evaluate.results import RESULT_FIELDS

        out = self.root / "eval"
        evaluation.write(out / name)
        tmp = out / f"{name}.{os.getpid()}.tmp.npz"
        np.savez(tmp, policy=evaluation.policy, epochs=np.asarray(evaluation.epochs),
                 **{k: getattr(evaluation, k) for k in RESULT_FIELDS})
        os.replace(tmp, out / f"{name}.npz")
        return evaluation


def _eval_name(run_dir: Path, instances_path: Path) -> str:
    """The name under eval/ of `run_dir`'s evaluation on the instances."""
    return f"{run_dir.name}__{instances_path.stem}"


def per_seed_rates(evaluation) -> np.ndarray:
    """Push success rate of every checkpoint × seed: [C, S]."""
    return np.asarray(evaluation.success, dtype=float).mean(axis=2)


def _finished(run_dir: Path, last: int) -> bool:
    """Whether `run_dir` holds its final checkpoint (epochs, or TQC episodes) already."""
    from mjx_tamp.evaluate.run import checkpoint_epochs

    return (run_dir / "checkpoints").is_dir() and last in checkpoint_epochs(run_dir)


def write_csv(path: Path, header: tuple[str, ...], rows) -> None:
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(rows)


def _copy_atomic(src: Path, dst: Path) -> None:
    tmp = dst.with_name(dst.name + ".tmp")
    shutil.copyfile(src, tmp)
    os.replace(tmp, dst)


def _use_compilation_cache(path: Path) -> None:
    """Persistent XLA cache: equal programs (e.g. one learner's evaluator across dataset sizes, or a
    resumed experiment) compile once."""
    import jax

    jax.config.update("jax_compilation_cache_dir", str(path))
    jax.config.update("jax_persistent_cache_min_compile_time_secs", 1.0)
