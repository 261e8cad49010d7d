"""The host loop of online training: resumable runs, checkpoints, per-round metrics, NaN guard.

A run directory holds
- config.json: the resolved OnlineConfig,
- metrics.csv: one row per (round, seed) (learners.history.History; its `epoch` column is the round),
- metrics.png: success rates and losses vs round (median over seeds, band min-max), redrawn at each checkpoint,
- checkpoints/<episodes>/: every seed's TQC state after that many episodes per seed, all kept, for
  evaluation (learners.tqc_checkpoint.load_tqc_checkpoint),
- resume/<episodes>/: the latest whole training carry (replay buffers included).
Calling `fit` again on the same directory resumes after the last saved round. Seeds are split over the
devices of the programs (learners.sharding); checkpoints hold exactly `config.seeds` seeds.
"""

from __future__ import annotations

import csv
import dataclasses
import time
from pathlib import Path
from typing import Any, Callable

import jax
import jax.numpy as jnp
import numpy as np
from tqdm.auto import tqdm

from learners.checkpoint import Checkpoints
from learners.curves import plot_history
from learners.history import History
from learners.runs import check_same_run, last_saved, raise_if_non_finite
from learners.tqc_checkpoint import tqc_meta
from mjx_tamp.env import task
from mjx_tamp.online import config as config_io
from mjx_tamp.online.config import OnlineConfig, OnlineConfigError
from mjx_tamp.online.program import Programs

SUMMED = ("_steps", "_episodes", "fallen", "failed")  # metric names (suffixes) that add up over rounds
CURVE_PANELS = {"success rate": ("success_rate", "final_success_rate"),  # metrics.png: y label → columns
                "critic loss": ("critic_loss",), "actor loss": ("actor_loss",)}


@dataclasses.dataclass(frozen=True)
class OnlineResult:
    """What a finished run produced; per-seed lists. `state`: the final runners (leading seed axis)."""

    out_dir: str
    checkpoints: list[str]
    episodes: int                     # per seed
    resumed_from: int | None          # episodes per seed at the restored checkpoint
    final: dict[str, list[float]]     # the last round's metrics
    totals: dict[str, list[float]]    # contact counts, fallen and failed episodes over the whole run
    state: Any = dataclasses.field(repr=False)

    def to_json(self) -> dict[str, Any]:
        record = dataclasses.asdict(self)
        del record["state"]
        return record


def fit(config: OnlineConfig, progs: Programs, out_dir: str | Path, progress: bool = True,
        on_round: Callable[[int, dict[str, np.ndarray]], None] | None = None) -> OnlineResult:
    """Train `config.seeds` seeds for `config.episodes` episodes each into `out_dir`, resuming if possible.

    `on_round(round, metrics)` is called after each round with per-seed metrics. Raises
    OnlineConfigError for a conflicting run directory and NonFiniteLossError (keeping earlier
    checkpoints) when a loss or statistic becomes NaN or infinite.
    """
    out = Path(out_dir)
    _check_resumable(out, config)
    parallel = progs.parallel
    runners = progs.init_runners(config)
    out.mkdir(parents=True, exist_ok=True)
    ckpts = Checkpoints(out / "checkpoints")
    resume = Checkpoints(out / "resume", max_to_keep=1)
    bar = None
    try:
        start = last_saved(resume, config.episodes, "episodes", "--episodes", OnlineConfigError)
        config_io.save(config, out / "config.json")
        if start:
            runners, _ = resume.restore(start, parallel.layout(runners))
        runners = parallel.shard(runners)
        history = History(out / "metrics.csv", keep_through=start // config.envs)
        bar = tqdm(total=config.episodes, initial=start, unit="episode", desc=f"tqc on {parallel.describe()}",
                   disable=not progress)
        for round_ in range(start // config.envs + 1, config.rounds + 1):
            tic = time.perf_counter()
            runners, metrics = progs.round(runners, jnp.bool_(round_ > 1))
            metrics = {k: v[:config.seeds] for k, v in jax.device_get(metrics).items()}
            episodes = round_ * config.envs
            history.append(round_, metrics)
            raise_if_non_finite(_non_finite(metrics), f"in round {round_}", round_, ckpts,
                                "Lower the learning rate or check the instances.")
            if episodes % config.checkpoint_every == 0 or round_ == config.rounds:
                meta = tqc_meta(config.tqc, episodes, config.seeds, task.ACTION_DIM, round=round_)
                saved = parallel.take(runners, config.seeds)
                ckpts.save(episodes, saved.learner, meta)
                resume.save(episodes, saved, meta)
                for saving in (ckpts, resume):  # orbax copies to host in the background, and the
                    saving.manager.wait_until_finished()  # next round donates these arrays
                plot_history(out / "metrics.csv", out / "metrics.png", CURVE_PANELS,
                             xlabel=f"round ({config.envs} episodes per seed)", title="tqc")
            rate = config.seeds * config.envs * config.horizon / (time.perf_counter() - tic)
            bar.set_postfix(success=f"{metrics['success_rate'].mean():.2f}", steps_s=f"{rate:.0f}")
            bar.update(config.envs)
            if on_round is not None:
                on_round(round_, metrics)
        checkpoints = [ckpts.path(e) for e in ckpts.epochs()]
    finally:
        if bar is not None:
            bar.close()
        ckpts.close()
        resume.close()
    final = history.last_epoch()
    return OnlineResult(str(out), checkpoints, config.episodes, start or None, final,
                        metric_totals(out / "metrics.csv", config.seeds), parallel.take(runners, config.seeds))


def _check_resumable(out: Path, config: OnlineConfig) -> None:
    """A run already in `out` must differ from `config` at most in `episodes`."""
    path = out / "config.json"
    old = (config_io.to_json(dataclasses.replace(config_io.load(path), episodes=config.episodes))
           if path.exists() else None)
    check_same_run(out, old, config_io.to_json(config), OnlineConfigError)


def _non_finite(metrics: dict[str, np.ndarray]) -> np.ndarray:
    """Per seed: any metric of the round is NaN or infinite."""
    bad = np.zeros_like(np.asarray(metrics["success_rate"]), bool)
    for value in metrics.values():
        bad |= ~np.isfinite(np.asarray(value, float))
    return bad


def metric_totals(path: Path, seeds: int) -> dict[str, list[float]]:
    """Sums over all rounds in metrics.csv of the counted metrics, per seed."""
    totals: dict[str, list[float]] = {}
    with path.open(newline="") as f:
        for row in csv.DictReader(f):
            for name, value in row.items():
                if name.endswith(SUMMED):
                    totals.setdefault(name, [0.0] * seeds)[int(row["seed"])] += float(value)
    return totals
