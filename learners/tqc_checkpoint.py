"""TQC checkpoints of an online run: every seed's learner state, by episodes trained per seed.

Layout: <run>/checkpoints/<episodes>/{state, meta} (learners.checkpoint.Checkpoints); meta holds the
TQC configuration, the seed count and the action width, so a checkpoint alone rebuilds its learner for evaluation.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

import jax

from learners.checkpoint import Checkpoints, Restored, saved_step
from learners.tqc import TQCConfig, make


@dataclasses.dataclass(frozen=True)
class TQCRun:
    """What a TQC checkpoint tells about its run (`Restored.config` of a TQC checkpoint)."""

    algo: TQCConfig
    seeds: int


def tqc_meta(config: TQCConfig, episodes: int, seeds: int, action_dim: int, **extra) -> dict[str, Any]:
    """Checkpoint metadata; `extra` (JSON values) records the run around the learner."""
    return {"episodes": episodes, "seeds": seeds, "algo": {"name": config.name, **dataclasses.asdict(config)},
            "dims": {"action": action_dim}, **extra}


def is_tqc_run(run_dir: str | Path) -> bool:
    """Whether the checkpoints of `run_dir` are TQC's (else the offline learners', learners.checkpoint)."""
    ckpts = Checkpoints(Path(run_dir) / "checkpoints", read_only=True)
    try:
        saved = ckpts.epochs()
        return bool(saved) and ckpts.read_meta(saved[-1]).get("algo", {}).get("name") == TQCConfig.name
    finally:
        ckpts.close()


def load_tqc_checkpoint(run_dir: str | Path, episodes: int | None = None) -> Restored:
    """The TQC checkpoint of `run_dir` after `episodes` episodes per seed (default: the latest).

    `Restored.config` is a TQCRun, `Restored.epoch` holds the episodes and `Restored.state` (a
    TQCState) has a leading seed axis; `Restored.policy_params()` and `learner.act` are used as for
    the offline learners' checkpoints.
    """
    with saved_step(run_dir, episodes, "after {} episodes", "mjx-tamp train tqc") as (ckpts, episodes):
        meta = ckpts.read_meta(episodes)
        fields = {k: tuple(v) if isinstance(v, list) else v for k, v in meta["algo"].items() if k != "name"}
        config = TQCConfig(**fields)
        tqc = make(config, meta["dims"]["action"])
        seeds = meta["seeds"]
        like = jax.eval_shape(jax.vmap(tqc.init), jax.random.split(jax.random.PRNGKey(0), seeds))
        state, _ = ckpts.restore(episodes, like)
    return Restored(TQCRun(config, seeds), tqc, state, episodes)
