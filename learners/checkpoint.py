"""Orbax checkpoints of a run: every seed's full training carry plus JSON metadata.

Layout: <run>/checkpoints/<epoch>/{state, meta}; meta holds the resolved config, the epoch, the
normalisation statistics and the data dimensions, so a checkpoint alone rebuilds its learner.
Arrays are restored where `like` places them (by default on the first device), never on the devices
that saved them, so a checkpoint written on several devices loads on one and vice versa.
"""

from __future__ import annotations

import contextlib
import dataclasses
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import jax
import orbax.checkpoint as ocp

from learners import config as config_io
from learners.errors import LearnerError
from learners.learner import Learner, Spec
from learners.normalize import NormStats
from learners.train import Runner, programs, seed_keys


class Checkpoints:
    """Saves and restores the stacked runners of all seeds, one checkpoint per saved epoch."""

    def __init__(self, directory: Path, max_to_keep: int | None = None, read_only: bool = False):
        self.directory = Path(directory).resolve()
        options = ocp.CheckpointManagerOptions(max_to_keep=max_to_keep, create=not read_only,
                                               read_only=read_only,
                                               cleanup_tmp_directories=not read_only)
        self.manager = ocp.CheckpointManager(self.directory, options=options)

    def epochs(self) -> list[int]:
        return sorted(self.manager.all_steps())

    def path(self, epoch: int) -> str:
        return str(self.directory / str(epoch))

    def save(self, epoch: int, runners: Runner, meta: dict[str, Any]) -> None:
        self.manager.save(epoch, args=ocp.args.Composite(
            state=ocp.args.StandardSave(runners), meta=ocp.args.JsonSave(meta)))
        # Orbax copies arrays to the host in the background; the next training step donates them.
        self.manager.wait_until_finished()

    def restore(self, epoch: int, like: Runner) -> tuple[Runner, dict[str, Any]]:
        """The runners saved at `epoch`, with the structure, shapes, dtypes and placement of `like`
        (arrays or jax.ShapeDtypeStruct; leaves without a sharding go to the first device)."""
        out = self.manager.restore(epoch, args=ocp.args.Composite(
            state=ocp.args.StandardRestore(_placed(like)), meta=ocp.args.JsonRestore()))
        return out.state, out.meta

    def read_meta(self, epoch: int) -> dict[str, Any]:
        return self.manager.restore(epoch, args=ocp.args.Composite(meta=ocp.args.JsonRestore())).meta

    def close(self) -> None:
        self.manager.wait_until_finished()
        self.manager.close()


def _placed(like):
    first = jax.sharding.SingleDeviceSharding(jax.devices()[0])
    return jax.tree.map(lambda x: jax.ShapeDtypeStruct(
        x.shape, x.dtype, sharding=first if x.sharding is None else x.sharding), like)


def checkpoint_meta(config, epoch: int, spec: Spec, action_dim: int) -> dict[str, Any]:
    return {"epoch": epoch, "config": config_io.to_json(config), "norm": spec.norm.to_json(),
            "dims": {"obs": spec.obs_dim, "goal": spec.goal_dim, "action": action_dim}}


@dataclasses.dataclass(frozen=True)
class Restored:
    """A checkpoint loaded for use: `state` has a leading seed axis (vmap `learner.policy` over it)."""

    config: config_io.TrainConfig
    learner: Learner
    state: Any
    epoch: int

    def policy_params(self):
        """`act` parameters of every seed, stacked: use `jax.vmap(learner.act, (0, ...))`."""
        return jax.vmap(self.learner.policy)(self.state)


def load_checkpoint(run_dir: str | Path, epoch: int | None = None) -> Restored:
    """The checkpoint of `run_dir` at `epoch` (default: the latest)."""
    with saved_step(run_dir, epoch, "at epoch {}", "mjx-tamp train") as (ckpts, epoch):
        meta = ckpts.read_meta(epoch)
        config = config_io.from_json(meta["config"])
        dims = meta["dims"]
        spec = Spec(NormStats.from_json(meta["norm"]), dims["obs"], dims["goal"])
        progs = programs(config, dims["action"])
        like = jax.eval_shape(lambda: progs.init_runners(seed_keys(config), spec))
        runners, _ = ckpts.restore(epoch, like)
    return Restored(config, progs.learner, runners.state, epoch)


@contextlib.contextmanager
def saved_step(run_dir: str | Path, step: int | None, which: str, train_command: str) -> Iterator[tuple[Checkpoints, int]]:
    """The read-only checkpoints of `run_dir` and the saved `step` to restore (default: the latest);
    LearnerError when there is none or not that one (`which` names a step in messages: "at epoch {}")."""
    ckpts = Checkpoints(Path(run_dir) / "checkpoints", read_only=True)
    try:
        saved = ckpts.epochs()
        if not saved:
            raise LearnerError(f"{run_dir} holds no checkpoints; train first with `{train_command}`")
        step = saved[-1] if step is None else step
        if step not in saved:
            raise LearnerError(f"{run_dir} has no checkpoint {which.format(step)}; saved: {saved}")
        yield ckpts, step
    finally:
        ckpts.close()
