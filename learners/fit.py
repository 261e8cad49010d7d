"""The host training loop: resumable runs with checkpoints, per-epoch losses and progress.

A run directory holds `config.json` (the resolved configuration), `losses.csv`, `losses.png` (train and
validation loss vs epoch, redrawn at each checkpoint) and `checkpoints/`.
Calling `fit` again on the same directory resumes from its last checkpoint. Seeds are split over the
devices (learners.sharding); checkpoints hold exactly `config.seeds` seeds, whatever the device count.
"""

from __future__ import annotations

import dataclasses
import logging
import time
from pathlib import Path
from typing import Any, Callable

import jax
import numpy as np
from tqdm.auto import tqdm

from learners import config as config_io
from learners.checkpoint import Checkpoints, checkpoint_meta
from learners.config import TrainConfig
from learners.curves import plot_history
from learners.dataset import load_dataset
from learners.errors import LearnerError
from learners.history import History
from learners.runs import check_same_run, last_saved, raise_if_non_finite
from learners.sharding import data_parallel
from learners.train import programs, seed_keys, spec_of

LOSS_PANELS = {"loss": ("train_loss", "valid_loss")}  # losses.png: y label → losses.csv columns
log = logging.getLogger(__name__)


@dataclasses.dataclass(frozen=True)
class FitResult:
    """What a finished run produced; `state` is the final learner state of all seeds (leading axis)."""

    out_dir: str
    checkpoints: list[str]
    epochs: int
    final_train_loss: list[float]  # per seed, mean over the last epoch's gradient steps
    final_valid_loss: list[float]  # per seed, on the validation split after the last epoch
    resumed_from: int | None
    devices: list[str]             # the devices the seeds were split over
    state: Any = dataclasses.field(repr=False)

    def to_json(self) -> dict[str, Any]:
        record = dataclasses.asdict(self)
        del record["state"]
        return record


def fit(config: TrainConfig, out_dir: str | Path, progress: bool = True,
        on_epoch: Callable[[int, dict[str, np.ndarray]], None] | None = None,
        devices: int | list | None = None) -> FitResult:
    """Train `config.seeds` seeds for `config.epochs` epochs into `out_dir`, resuming if possible.

    The seeds are split over `devices` (`learners.sharding.data_parallel`: default all of them); the
    results do not depend on how many. `on_epoch(epoch, metrics)` is called after each epoch with
    per-seed metrics. Raises
    LearnerError for bad data or a conflicting run directory before training starts, and
    NonFiniteLossError (keeping earlier checkpoints) when a loss becomes NaN or infinite.
    """
    out = Path(out_dir)
    _check_resumable(out, config)
    dataset = load_dataset(config.data, config.algo.needs_next_obs)
    parallel = data_parallel(devices)
    log.info("training %d seeds on %s", config.seeds, parallel.describe())
    progs = programs(config, dataset.action_dim, parallel)
    spec = spec_of(dataset)
    runners = progs.init_runners(seed_keys(config), spec)
    data = parallel.replicate(dataset.data)
    out.mkdir(parents=True, exist_ok=True)
    ckpts = Checkpoints(out / "checkpoints", config.max_checkpoints)
    bar = None
    try:
        start = last_saved(ckpts, config.epochs, "epochs", "--epochs", LearnerError)
        config_io.save(config, out / "config.json")
        if start:
            runners, _ = ckpts.restore(start, parallel.layout(runners))
        runners = parallel.shard(runners)
        history = History(out / "losses.csv", keep_through=start)
        bar = tqdm(total=config.epochs, initial=start, unit="epoch", disable=not progress,
                   desc=f"{config.algo.name} on {parallel.describe()}")
        for epoch in range(start + 1, config.epochs + 1):
            tic = time.perf_counter()
            runners, metrics = progs.epoch(runners, data)
            metrics = {k: v[:config.seeds] for k, v in jax.device_get(metrics).items()}
            history.append(epoch, metrics)
            raise_if_non_finite(~(np.isfinite(metrics["train/loss"]) & np.isfinite(metrics["valid/loss"])),
                                f"at epoch {epoch}", epoch, ckpts, "Lower the learning rates or check the dataset.")
            if epoch % config.checkpoint_every == 0 or epoch == config.epochs:
                ckpts.save(epoch, parallel.take(runners, config.seeds),
                           checkpoint_meta(config, epoch, spec, dataset.action_dim))
                plot_history(out / "losses.csv", out / "losses.png", LOSS_PANELS, title=config.algo.name)
            steps_per_s = config.seeds * config.steps_per_epoch / (time.perf_counter() - tic)
            bar.set_postfix(train=f"{metrics['train/loss'].mean():.4g}",
                            valid=f"{metrics['valid/loss'].mean():.4g}", steps_s=f"{steps_per_s:.0f}")
            bar.update(1)
            if on_epoch is not None:
                on_epoch(epoch, metrics)
        checkpoints = [ckpts.path(e) for e in ckpts.epochs()]
    finally:
        if bar is not None:
            bar.close()
        ckpts.close()
    final = history.last_epoch()
    return FitResult(str(out), checkpoints, config.epochs, final["train_loss"], final["valid_loss"],
                     start or None, parallel.devices, parallel.take(runners, config.seeds).state)


def _check_resumable(out: Path, config: TrainConfig) -> None:
    """A run already in `out` must differ from `config` at most in `epochs`."""
    path = out / "config.json"
    old = (config_io.to_json(dataclasses.replace(config_io.load(path), epochs=config.epochs))
           if path.exists() else None)
    check_same_run(out, old, config_io.to_json(config), LearnerError)
